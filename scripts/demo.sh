#!/usr/bin/env bash
# The main job: build, then run the online estimator on the bundled real recordings and on a
# simulated gait, printing accuracy against the reference (offset removed, either sign, first 8 s
# excluded).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=$(mktemp -d)
for f in data/*.csv; do
  name=$(basename "$f" .csv)
  build/bin/jointflow-offline "$f" -o "$out/$name.angles.csv" --quiet
  echo "== $name"
  build/bin/jointflow-eval "$out/$name.angles.csv" --ref "$f" --exclude-first 8 --allow-sign-flip
done
build/bin/jointflow-sim --duration 90 --rate 100 --gyr-noise 0.01 --acc-noise 0.05 --out "$out/sim_gait.csv"
build/bin/jointflow-offline "$out/sim_gait.csv" -o "$out/sim_gait.angles.csv" --quiet
echo "== simulated gait, 100 Hz, 90 s, rigid"
build/bin/jointflow-eval "$out/sim_gait.angles.csv" --ref "$out/sim_gait.csv" --exclude-first 8
echo "outputs in $out"
