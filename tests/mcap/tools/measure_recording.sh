#!/usr/bin/env bash
# Measures the recorder: SENSORS x RATE Hz of ImuSample for SECONDS, replayed in real time by
# jointflow-replay on loopback (SHM + UDP), recorded by jointflow-record. Reports loss (sequence
# gaps and missing samples), recorder CPU time and file size.
# usage: measure_recording.sh BIN_DIR WORK_DIR [SENSORS RATE SECONDS DOMAIN]
set -euo pipefail
bin=$(cd "$1" && pwd) work=$2 sensors=${3:-8} rate=${4:-1000} seconds=${5:-60} domain=${6:-88}
rm -rf "$work" && mkdir -p "$work" && cd "$work"
{
  for i in $(seq 0 $((sensors - 1))); do echo "sensor { id: \"imu$i\" }"; done
  for i in $(seq 0 2 $((sensors - 1))); do echo "joint { id: \"j$i\" proximal: \"imu$i\" distal: \"imu$((i + 1))\" }"; done
  echo "dds { domain_id: $domain }"
  echo "mode: LIVE"
} > cfg.pbtxt
"$bin/make_imu_recording" src.mcap "$sensors" "$rate" "$seconds"
"$bin/jointflow-record" --config cfg.pbtxt -o rec.mcap --topic jointflow/imu 2> rec.log &
rec=$!
"$bin/jointflow-replay" --config cfg.pbtxt --topic jointflow/imu --wait-readers 1 --rate 1 src.mcap 2> replay.log
sleep 1
# utime + stime of the recorder, in clock ticks (fields 14 and 15 of /proc/PID/stat)
read -r ut st < <(awk '{print $14, $15}' "/proc/$rec/stat")
start_ticks=$(awk '{print $22}' "/proc/$rec/stat")
uptime_ticks=$(awk -v hz="$(getconf CLK_TCK)" '{printf "%d", $1 * hz}' /proc/uptime)
kill -INT "$rec"
wait "$rec"
hz=$(getconf CLK_TCK)
"$bin/jointflow-record" info rec.mcap > info.txt
expected=$((sensors * rate * seconds))
got=$(awk '$1 == "jointflow/imu" && $2 ~ /^imu/ {n += $3} END {print n + 0}' info.txt)
missing=$(awk '$1 == "jointflow/imu" && $2 ~ /^imu/ {gsub(/[()]/, "", $0); for (i = 1; i <= NF; i++) if ($i == "missing") m += $(i + 1)} END {print m + 0}' info.txt)
size=$(stat -c %s rec.mcap)
identical=yes
"$bin/mcap_payload_diff" src.mcap rec.mcap jointflow/imu || identical=no
echo "samples expected $expected, recorded $got, sequence-missing $missing, payloads bit-identical: $identical"
# Arithmetic in awk (bc is not installed by setup).
awk -v ut="$ut" -v st="$st" -v hz="$hz" -v up="$uptime_ticks" -v t0="$start_ticks" 'BEGIN {
  cpu = (ut + st) / hz; wall = (up - t0) / hz
  printf "recorder CPU %.2f s over %.2f s wall (%.1f %% of one core)\n", cpu, wall, 100 * cpu / wall }'
awk -v b="$size" -v n="$expected" 'BEGIN { printf "file %.1f MiB (%d bytes, %.1f B/sample)\n", b / 1048576, b, b / n }'
grep -E "received|incomplete" rec.log || echo "(recorder log has no received/incomplete line)"
# A measurement that lost samples or changed them is a failed measurement: exit non-zero.
[ "$got" -eq "$expected" ] && [ "$missing" -eq 0 ] && [ "$identical" = yes ]
