#!/usr/bin/env bash
# The runs of docs/SERVICES-BENCH.md, "Angle frames and fewer wake-ups": one RESULT line per run,
# prefixed by its row's label. Run on an idle machine (the figures are CPU and latency).
# usage: services/bench/wakeups_table.sh BUILD_DIR [OLD_BUILD_DIR]
#   OLD_BUILD_DIR: a build of an earlier commit; its own services_throughput runs its own services
#   (the "before" row). Each run is bounded by services_throughput's --timeout.
set -euo pipefail
build=$(cd "$1" && pwd)
old=${2:-}
run() {  # run LABEL BENCH_BIN BIN_DIR ARGS...
  local label=$1 bench=$2 bin=$3
  shift 3
  local out
  out=$("$bench" --bin-dir "$bin" --duration 10 "$@" 2>&1 | grep '^RESULT' || echo "RESULT failed")
  echo "$label | $out"
}
new() { local label=$1; shift; run "$label" "$build/bin/services_throughput" "$build/bin" "$@"; }
for _ in 1 2 3; do
  new "8 shm K10" --joints 4 --transport shm --batch-ticks 10
  new "8 shm K10 per-sample hb20" --joints 4 --transport shm --batch-ticks 10 --angle-layout per-sample \
      --dds-extra "live_heartbeat_ms: 20"
  [ -n "$old" ] && run "8 shm K10 before" "$old/bin/services_throughput" "$old/bin" --joints 4 --transport shm --batch-ticks 10
  new "32 shm K4" --joints 16 --transport shm --batch-ticks 4
  new "32 udp K4" --joints 16 --transport udp --batch-ticks 4
  new "64 shm K2" --joints 32 --transport shm --batch-ticks 2
done
for _ in 1 2; do new "8 udp K10" --joints 4 --transport udp --batch-ticks 10; done
new "8 shm K16" --joints 4 --transport shm --batch-ticks 16
new "8 shm K1" --joints 4 --transport shm --batch-ticks 1
new "64 udp K2" --joints 32 --transport udp --batch-ticks 2
