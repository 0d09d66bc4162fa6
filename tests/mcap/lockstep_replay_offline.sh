#!/usr/bin/env bash
# Lockstep through a recording: the bundled OpenAXES CSV runs through gateway -> fitter -> fusion
# in lockstep, as fast as the services go, while jointflow-record records every topic and is
# stopped for 2 s in the middle. The recorder
# is not one of the consumers the gateway waits for; in lockstep the IMU and angle writers are
# flow-controlled, so they wait for it instead of overwriting what it has not acknowledged (before,
# this run had to be paced at 10x real time, or a loaded machine lost samples). Then
#   1. export --csv of the recording gives jointflow-offline the same input as the original CSV
#      (same angles, cmp), and export --angles equals the fusion service's own angle CSV;
#   2. jointflow-replay --lockstep of the recorded IMU samples into a fresh fitter + fusion gives
#      those same angles, bit for bit.
# LAYOUT (default IMU_LAYOUT_FRAMES) is the gateway's gateway.imu_layout: the recorder unpacks
# frames into one ImuSample per reading, so with IMU_LAYOUT_PER_READING the recording is what the
# gateway wrote before frames existed (an "old" recording), replayed into today's consumers.
# ANGLE_LAYOUT (default ANGLE_LAYOUT_FRAMES) is the fusion's dds.angle_layout: the recorder unpacks
# AngleFrames into one JointAngle per angle, so export --angles must equal the fusion's CSV either way.
# usage: lockstep_replay_offline.sh BIN_DIR SOURCE_DIR WORK_DIR DOMAIN [LAYOUT [ANGLE_LAYOUT]]
set -euo pipefail
source "$(dirname "$0")/checks.sh"
source "$(dirname "$0")/processes.sh"
bin=$(cd "$1" && pwd) src=$(cd "$2" && pwd) work=$3 domain=$4 layout=${5:-IMU_LAYOUT_FRAMES}
angle_layout=${6:-ANGLE_LAYOUT_FRAMES}
rm -rf "$work" && mkdir -p "$work" && cd "$work"
cat > cfg.pbtxt <<CFG
sensor { id: "proximal" } sensor { id: "distal" }
joint { id: "joint" proximal: "proximal" distal: "distal" }
dds { domain_id: $domain profiles_file: "$src/deploy/jointflow-qos.xml" participant_profile: "jointflow_localhost" angle_layout: $angle_layout }
mode: LOCKSTEP
gateway { imu_layout: $layout source: SOURCE_CSV csv { path: "$src/data/openaxes_circle-100.csv" t_sensor: "proximal" s_sensor: "distal" } }
CFG

start rec "$bin/jointflow-record" -c cfg.pbtxt -o live.mcap
wait_log rec "recording"
start fitter "$bin/jointflow-fitter" -c cfg.pbtxt --exit-at-end
start fusion "$bin/jointflow-fusion" -c cfg.pbtxt --exit-at-end --angles-out "live-{joint}.csv"
wait_log fitter ready
wait_log fusion ready
# The recorder discovers the gateway only once the gateway runs, and lockstep waits only for its
# consumers: the gateway also waits for the recorder's IMU reader (3 readers), or the recorder
# could miss the first samples (seen: its first sample was number 672).
# The fusion says which angle layout it writes: the path this run is about.
if [ "$angle_layout" = ANGLE_LAYOUT_FRAMES ]; then wait_log fusion "publishing angles in AngleFrames"
else wait_log fusion "publishing angles one JointAngle each"; fi
start gateway "$bin/jointflow-gateway" -c cfg.pbtxt --wait-readers 3
# Stall the recorder (SIGSTOP, 2 s) as soon as the samples flow: the run takes under a second, so
# without flow control the writers' KEEP_LAST 2000 would overwrite thousands it never received.
wait_log gateway "replaying"
kill -STOP "$(cat rec.pid)"
sleep 2
kill -CONT "$(cat rec.pid)"
wait_exit gateway
# The layout asked for is the one used (a gateway ignoring the option would pass the rest).
case $layout in
  IMU_LAYOUT_FRAMES) grep -q "publishing ImuFrames on jointflow/imu_frame" gateway.log || fail "gateway: no frames" ;;
  *) grep -q "publishing one ImuSample per reading on jointflow/imu" gateway.log || fail "gateway: not per reading" ;;
esac
wait_exit fitter
wait_exit fusion
sleep 1
kill -INT "$(cat rec.pid)"
wait_exit rec
"$bin/jointflow-record" info live.mcap | tee info.txt
expect_no_gaps info.txt

"$bin/jointflow-record" export live.mcap --csv export.csv --joint joint --angles "recorded-{joint}.csv"
"$bin/jointflow-offline" export.csv -o offline.csv -q
# The export is the input, exactly: offline on it equals offline on the original CSV.
"$bin/jointflow-offline" "$src/data/openaxes_circle-100.csv" -o offline_orig.csv -q
cmp offline.csv offline_orig.csv
# The recording holds the live angles exactly (their equality to offline is the services' own test).
cmp recorded-joint.csv live-joint.csv
echo "export == input; recorded angles == the fusion's own CSV"

start fitter2 "$bin/jointflow-fitter" -c cfg.pbtxt --exit-at-end
start fusion2 "$bin/jointflow-fusion" -c cfg.pbtxt --exit-at-end --angles-out "replay-{joint}.csv"
wait_log fitter2 ready
wait_log fusion2 ready
start replay "$bin/jointflow-replay" -c cfg.pbtxt --lockstep --fast --topic jointflow/imu live.mcap
wait_exit replay
wait_exit fitter2
wait_exit fusion2
cmp replay-joint.csv offline.csv
echo "lockstep replay angles == jointflow-offline on the exported CSV ($(($(wc -l < offline.csv) - 1)) angles)"
