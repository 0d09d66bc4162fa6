#!/usr/bin/env bash
# The main job: set up and build, then
#  1. run the three services (gateway, fitter, fusion) over Fast DDS on this machine, in lockstep,
#     on a bundled real recording, and check their angles equal jointflow-offline's bit for bit;
#  2. print the accuracy of the online estimator on every bundled recording and on a simulated
#     gait (offset removed, either sign for the robot data, first 8 s excluded).
# For the live pipeline on the simulator, showing angles until Ctrl-C: deploy/run-pipeline.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=$(mktemp -d)
echo "== services in lockstep on data/openaxes_circle-100.csv (deploy/knee-recording.pbtxt)"
JF_PRINT_EVERY=500 JF_ANGLES_OUT="$out/lockstep.csv" deploy/run-pipeline.sh deploy/knee-recording.pbtxt
build/bin/jointflow-offline data/openaxes_circle-100.csv -o "$out/offline.csv" --quiet
if cmp -s "$out/lockstep.csv" "$out/offline.csv"; then
  echo "lockstep services output == jointflow-offline output ($(($(wc -l < "$out/offline.csv") - 1)) angles, bit for bit)"
else
  echo "lockstep services output differs from jointflow-offline" >&2
  exit 1
fi
for f in data/*.csv; do
  name=$(basename "$f" .csv)
  build/bin/jointflow-offline "$f" -o "$out/$name.angles.csv" --quiet
  echo "== accuracy: $name"
  build/bin/jointflow-eval "$out/$name.angles.csv" --ref "$f" --exclude-first 8 --allow-sign-flip
done
build/bin/jointflow-sim --duration 90 --rate 100 --gyr-noise 0.01 --acc-noise 0.05 --out "$out/sim_gait.csv" >/dev/null
build/bin/jointflow-offline "$out/sim_gait.csv" -o "$out/sim_gait.angles.csv" --quiet
echo "== accuracy: simulated gait, 100 Hz, 90 s, rigid (flexion positive, no sign flip)"
build/bin/jointflow-eval "$out/sim_gait.angles.csv" --ref "$out/sim_gait.csv" --exclude-first 8
echo "outputs in $out"
