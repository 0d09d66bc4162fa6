#!/usr/bin/env bash
# DDS round trip: a synthetic 4 x 1 kHz IMU recording is replayed and recorded (A), A is replayed
# and recorded again (B); the samples of src, A and B must be bit-identical with no gap. Then a
# recorder is killed with SIGKILL mid-stream: `info` reports the cut and `recover` makes the file
# complete again.
# usage: record_replay_roundtrip.sh BIN_DIR WORK_DIR DOMAIN
set -euo pipefail
source "$(dirname "$0")/checks.sh"
bin=$(cd "$1" && pwd) work=$2 domain=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
cat > cfg.pbtxt <<CFG
sensor { id: "imu0" } sensor { id: "imu1" } sensor { id: "imu2" } sensor { id: "imu3" }
joint { id: "a" proximal: "imu0" distal: "imu1" }
joint { id: "b" proximal: "imu2" distal: "imu3" }
dds { domain_id: $domain }
mode: LIVE
CFG
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true
}
trap cleanup EXIT
trap 'echo "FAILED at line $LINENO"; tail -n 3 ./*.log' ERR

record() {  # record OUT: starts a recorder in the background, waits until it is subscribed
  "$bin/jointflow-record" --config cfg.pbtxt -o "$1" --topic jointflow/imu --log-level info 2> "$1.log" &
  pids+=($!)
  echo $! > "$1.pid"
}
stop() {  # stop OUT: SIGINT, wait for a clean close
  local pid; pid=$(cat "$1.pid")
  kill -INT "$pid"
  wait "$pid"
}

"$bin/make_imu_recording" src.mcap 4 1000 4
record a.mcap
"$bin/jointflow-replay" --config cfg.pbtxt --topic jointflow/imu --wait-readers 1 --rate 1 src.mcap 2> replay_a.log
sleep 1
stop a.mcap
"$bin/mcap_payload_diff" src.mcap a.mcap jointflow/imu

# B also stops its recorder for 3 s mid-stream (SIGSTOP): 6,000 samples per sensor go out meanwhile,
# three times the writer's history. The replay must wait for the recorder instead of overwriting
# what it has not acknowledged (before it did, a recorder that stalled lost samples; CI saw 2,918).
record b.mcap
"$bin/jointflow-replay" --config cfg.pbtxt --topic jointflow/imu --wait-readers 1 --rate 2 a.mcap 2> replay_b.log &
rp=$!
pids+=($rp)
for _ in $(seq 1 200); do grep -q "samples to replay" replay_b.log && break; sleep 0.05; done
sleep 0.3
kill -STOP "$(cat b.mcap.pid)"
sleep 3
kill -CONT "$(cat b.mcap.pid)"
wait "$rp"
# The recorder was stopped 3 s: the flow-controlled replay must have waited for it (measured 2.0 s).
expect_paused replay_b.log 1.0
sleep 1
stop b.mcap
"$bin/mcap_payload_diff" a.mcap b.mcap jointflow/imu
"$bin/jointflow-record" info b.mcap | tee info_b.txt
expect_state info_b.txt complete
expect_no_gaps info_b.txt

# SIGKILL mid-stream: the file is cut, readable, and recoverable.
record k.mcap
"$bin/jointflow-replay" --config cfg.pbtxt --topic jointflow/imu --wait-readers 1 --rate 1 src.mcap 2> replay_k.log &
rp=$!
pids+=($rp)
sleep 2.5
kill -9 "$(cat k.mcap.pid)"
kill -INT "$rp" 2>/dev/null || true
for _ in $(seq 1 100); do kill -0 "$rp" 2>/dev/null || break; sleep 0.2; done
"$bin/jointflow-record" info k.mcap | tee info_k.txt
expect_state info_k.txt TRUNCATED
"$bin/jointflow-record" recover k.mcap k_fixed.mcap
"$bin/jointflow-record" info k_fixed.mcap | tee info_kf.txt
expect_state info_kf.txt complete
echo "round trip OK"
