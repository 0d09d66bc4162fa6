#!/usr/bin/env bash
# `jointflow-record export --params` (issue 11, 5): the parameters of a live recording in
# jointflow-offline's --params-out layout, usable by `jointflow-eval plot --params`.
# The bundled OpenAXES CSV runs through gateway -> fitter -> fusion in lockstep while
# jointflow-record records every topic. Then
#   1. export --params equals jointflow-offline --params-out on the same CSV, byte for byte;
#      lockstep output equals offline bit for bit, so this is "the values the fitter published";
#   2. the export read every message the recording holds on jointflow/boundary (counted
#      independently by `jointflow-record info`), with no boundary missing;
#   3. `jointflow-eval plot timeline --params EXPORT` and `jointflow-eval --params EXPORT --json`
#      succeed, and the parameter-change figures equal those computed from offline's CSV.
# usage: export_params_plot.sh BIN_DIR SOURCE_DIR WORK_DIR DOMAIN
set -euo pipefail
source "$(dirname "$0")/checks.sh"
source "$(dirname "$0")/processes.sh"
bin=$(cd "$1" && pwd) src=$(cd "$2" && pwd) work=$3 domain=$4
input=$src/data/openaxes_circle-100.csv
rm -rf "$work" && mkdir -p "$work" && cd "$work"
cat > cfg.pbtxt <<CFG
sensor { id: "proximal" } sensor { id: "distal" }
joint { id: "joint" proximal: "proximal" distal: "distal" }
dds { domain_id: $domain profiles_file: "$src/deploy/jointflow-qos.xml" participant_profile: "jointflow_localhost" }
mode: LOCKSTEP
gateway { source: SOURCE_CSV csv { path: "$input" t_sensor: "proximal" s_sensor: "distal" } }
CFG

start rec "$bin/jointflow-record" -c cfg.pbtxt -o live.mcap
wait_log rec "recording"
start fitter "$bin/jointflow-fitter" -c cfg.pbtxt --exit-at-end
start fusion "$bin/jointflow-fusion" -c cfg.pbtxt --exit-at-end
wait_log fitter ready
wait_log fusion ready
sleep 1  # let the recorder match the fitter's and the fusion's writers before their first sample
start gateway "$bin/jointflow-gateway" -c cfg.pbtxt --wait-readers 3  # and the gateway's (lockstep_replay_offline.sh)
wait_exit gateway
wait_exit fitter
wait_exit fusion
sleep 1
kill -INT "$(cat rec.pid)"
wait_exit rec
"$bin/jointflow-record" info live.mcap > info.txt
expect_no_gaps info.txt

"$bin/jointflow-record" export live.mcap --params exported.csv --angles angles.csv --joint joint > export.log 2>&1 ||
  { cat export.log; fail "export failed"; }
cat export.log
"$bin/jointflow-offline" "$input" -o offline_angles.csv --params-out offline_params.csv -q

# 1. Same layout and values as offline, byte for byte (axis_info included: JointParameters
#    carries it).
cmp exported.csv offline_params.csv || {
  diff exported.csv offline_params.csv | head -10
  fail "export --params differs from jointflow-offline --params-out"
}
rows=$(($(wc -l < exported.csv) - 1))
[ "$rows" -ge 3 ] || fail "only $rows parameter rows exported"
echo "export --params == offline --params-out ($rows rows)"

# 2. The recording's own count: every message of jointflow/boundary (lockstep: every boundary,
#    none lost; preferred over the KEEP_LAST 1 jointflow/params) was read by the export.
recorded=$(awk '$1 == "jointflow/boundary" { for (i = 1; i <= NF; i++) if ($(i + 1) == "msgs") { print $i; exit } }' info.txt)
[ -n "$recorded" ] || { cat info.txt; fail "info.txt: no message count of jointflow/boundary"; }
grep -q "exported.csv: $rows parameter rows (scheduled windows and slip refits) from $recorded messages of jointflow/boundary" export.log ||
  fail "export.log does not account for the $recorded recorded boundaries: $(cat export.log)"
grep -q "boundaries are not in the recording" export.log && fail "export: boundaries missing"

# 3. jointflow-eval reads it, and finds the same parameter changes as in offline's CSV.
"$bin/jointflow-eval" plot timeline angles.csv --ref "$input" --params exported.csv --allow-sign-flip -o timeline.svg
grep -q "window boundary (fitted)" timeline.svg || fail "timeline.svg: no window boundaries from --params"
"$bin/jointflow-eval" angles.csv --ref "$input" --params exported.csv --allow-sign-flip --json > eval_export.json
"$bin/jointflow-eval" angles.csv --ref "$input" --params offline_params.csv --allow-sign-flip --json > eval_offline.json
grep -q '"param_change"' eval_export.json || fail "eval_export.json: no param_change"
cmp eval_export.json eval_offline.json || fail "jointflow-eval --params: export and offline give different reports"
echo "jointflow-eval plot/compare --params work on the export, same parameter changes as offline"
