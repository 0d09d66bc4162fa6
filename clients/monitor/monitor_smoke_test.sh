#!/usr/bin/env bash
# Live smoke test of jointflow-monitor: runs fitter + fusion + monitor (--csv) and a simulated
# gateway in real time on a private DDS domain, then checks the monitor's CSV: at least 100 angle
# messages seen for the joint, a message rate near the source rate, a finite angle and a fit status.
# Usage: monitor_smoke_test.sh BIN_DIR CONFIG WORK_DIR
set -u
BIN=$1 CONFIG=$2 WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
DOMAIN=$((100 + $$ % 100))
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
"$BIN/jointflow-fitter" -c "$CONFIG" --domain $DOMAIN --log-level warn >"$WORK/fitter.log" 2>&1 & pids+=($!)
"$BIN/jointflow-fusion" -c "$CONFIG" --domain $DOMAIN --log-level warn >"$WORK/fusion.log" 2>&1 & pids+=($!)
"$BIN/jointflow-monitor" -c "$CONFIG" --domain $DOMAIN --duration 16 --refresh 0.5 --no-table \
  --csv "$WORK/monitor.csv" >"$WORK/monitor.log" 2>&1 & mon=$!
sleep 2
timeout 30 "$BIN/jointflow-gateway" -c "$CONFIG" --domain $DOMAIN --sim --sim-duration 10 --rate 1 \
  --log-level warn >"$WORK/gateway.log" 2>&1 || { echo "FAIL: gateway exited $?"; cat "$WORK"/*.log; exit 1; }
wait $mon || { echo "FAIL: monitor exited $?"; cat "$WORK/monitor.log"; exit 1; }
# Best row: the one with the most angle messages (the stream has ended by the last rows).
awk -F, 'NR > 1 && $14 + 0 > best { best = $14 + 0; row = $0 } END { print row }' "$WORK/monitor.csv" >"$WORK/best.txt"
# The highest message rate seen while the stream ran.
max_rate=$(awk -F, 'NR > 1 && $10 + 0 > m { m = $10 + 0 } END { print m + 0 }' "$WORK/monitor.csv")
IFS=, read -r _ joint angle _ _ version fit _ _ _ _ _ _ total _ <"$WORK/best.txt"
echo "monitor: joint=$joint angles=$total max_rate_hz=$max_rate angle_deg=$angle params_version=$version fit=$fit"
ok=1
[ "${total:-0}" -ge 100 ] || { echo "FAIL: fewer than 100 angle messages"; ok=0; }
awk -v r="$max_rate" 'BEGIN { exit !(r >= 50) }' || { echo "FAIL: message rate $max_rate Hz < 50"; ok=0; }
[ "$angle" != "-" ] || { echo "FAIL: no finite angle"; ok=0; }
[ "$fit" != "-" ] || { echo "FAIL: no parameter message"; ok=0; }
[ $ok -eq 1 ] || { cat "$WORK"/*.log; exit 1; }
echo "monitor smoke test passed"
