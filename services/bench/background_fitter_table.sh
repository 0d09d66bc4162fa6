#!/usr/bin/env bash
# The runs of docs/SERVICES-BENCH.md, "The fitter in the background": one RESULT line per run,
# prefixed by its row's label. Run on an idle machine (the figures are CPU and latency).
# usage: services/bench/background_fitter_table.sh BUILD_DIR [OLD_BUILD_DIR]
#   OLD_BUILD_DIR: a build of an earlier commit; this build's services_throughput runs its
#   services (--bin-dir), alternating with this build's, for the "before" rows. Each run is
#   bounded by services_throughput's --timeout.
set -euo pipefail
build=$(cd "$1" && pwd)
old=${2:+$(cd "$2" && pwd)}
bench="$build/bin/services_throughput"
run() {  # run LABEL BIN_DIR ARGS...
  local label=$1 bin=$2
  shift 2
  local out
  out=$("$bench" --bin-dir "$bin" "$@" 2>&1 | grep '^RESULT' || echo "RESULT failed")
  echo "$label | $out"
}
long=(--duration 40 --steady-from 12)
for _ in 1 2 3; do
  [ -n "$old" ] && run "8 shm K10 40s before" "$old/bin" "${long[@]}" --joints 4 --transport shm --batch-ticks 10
  run "8 shm K10 40s" "$build/bin" "${long[@]}" --joints 4 --transport shm --batch-ticks 10
done
for _ in 1 2 3; do
  [ -n "$old" ] && run "32 shm K4 10s before" "$old/bin" --duration 10 --joints 16 --transport shm --batch-ticks 4
  run "32 shm K4 10s" "$build/bin" --duration 10 --joints 16 --transport shm --batch-ticks 4
done
for _ in 1 2 3; do run "32 udp K4 10s" "$build/bin" --duration 10 --joints 16 --transport udp --batch-ticks 4; done
for _ in 1 2 3; do run "64 shm K2 10s" "$build/bin" --duration 10 --joints 32 --transport shm --batch-ticks 2; done
for _ in 1 2 3; do run "32 shm K4 40s" "$build/bin" "${long[@]}" --joints 16 --transport shm --batch-ticks 4; done
# The same with the fits at normal priority (the option), for the comparison row.
for _ in 1 2 3; do
  run "32 shm K4 10s normal priority" "$build/bin" --duration 10 --joints 16 --transport shm --batch-ticks 4 \
      --config-extra "live { fitter_normal_priority: true }"
done
