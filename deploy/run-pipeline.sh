#!/usr/bin/env bash
# Starts jointflow-fitter, jointflow-fusion and jointflow-gateway on this machine from one config
# and shows the angles as they come (the fusion logs one angle line per joint every N samples).
# Ctrl-C stops all three cleanly (SIGINT: DDS entities deleted, no /dev/shm segments left).
#
# Usage: deploy/run-pipeline.sh [--webview[=PORT]] [CONFIG] [-- extra gateway options]
#   deploy/run-pipeline.sh                           # simulator, live, real time (deploy/knee-sim.pbtxt)
#   deploy/run-pipeline.sh deploy/knee-recording.pbtxt   # bundled recording, lockstep
#   deploy/run-pipeline.sh deploy/knee-sim.pbtxt -- --rate 5
#   deploy/run-pipeline.sh --webview                 # also jointflow-webview: open http://127.0.0.1:8088/
# Env: JF_BIN (default build/bin), JF_PRINT_EVERY (default 25), JF_ANGLES_OUT (fusion --angles-out),
#      JF_LOG_LEVEL (default info).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
webview_port=""
case "${1:-}" in
  --webview) webview_port=8088; shift ;;
  --webview=*) webview_port="${1#--webview=}"; shift ;;
esac
cfg="${1:-$here/knee-sim.pbtxt}"
[ $# -gt 0 ] && shift
[ "${1:-}" = "--" ] && shift
bin="${JF_BIN:-$root/build/bin}"
for exe in jointflow-gateway jointflow-fitter jointflow-fusion; do
  [ -x "$bin/$exe" ] || { echo "run-pipeline: $bin/$exe not found (build first, or set JF_BIN)" >&2; exit 2; }
done
[ -f "$cfg" ] || { echo "run-pipeline: no config file '$cfg'" >&2; exit 2; }
if [ -n "$webview_port" ] && [ ! -x "$bin/jointflow-webview" ]; then
  echo "run-pipeline: $bin/jointflow-webview not found (needs libcpp-httplib-dev; build first)" >&2
  exit 2
fi
lvl="${JF_LOG_LEVEL:-info}"
fusion_args=(--print-every "${JF_PRINT_EVERY:-25}")
[ -n "${JF_ANGLES_OUT:-}" ] && fusion_args+=(--angles-out "$JF_ANGLES_OUT")
lockstep=0
grep -Eq '^[[:space:]]*mode:[[:space:]]*LOCKSTEP' "$cfg" && lockstep=1
# In lockstep the consumers exit after the end of the stream; live services run until Ctrl-C.
end_args=()
[ "$lockstep" = 1 ] && end_args=(--exit-at-end)

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
trap 'exit 130' INT TERM

"$bin/jointflow-fitter" -c "$cfg" --log-level warn "${end_args[@]}" & pids+=($!)
"$bin/jointflow-fusion" -c "$cfg" --log-level "$lvl" "${fusion_args[@]}" "${end_args[@]}" & pids+=($!)
fusion_pid=$!
if [ -n "$webview_port" ]; then  # loopback only; stops with the pipeline
  "$bin/jointflow-webview" -c "$cfg" --log-level warn --bind 127.0.0.1 --port "$webview_port" & pids+=($!)
fi
sleep 1  # let fitter and fusion subscribe (lockstep waits for them anyway)
gw_args=(); [ "$lockstep" = 0 ] && gw_args=(--wait-readers 2)
"$bin/jointflow-gateway" -c "$cfg" --log-level "$lvl" "${gw_args[@]}" "$@" & pids+=($!)
gw_pid=$!
if [ "$lockstep" = 1 ]; then
  wait "$fusion_pid"
else
  wait "$gw_pid"   # finite sources end; UDP runs until Ctrl-C
  sleep 1
fi
