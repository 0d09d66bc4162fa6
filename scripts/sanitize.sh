#!/usr/bin/env bash
# Builds the fuzz targets (tests/fuzz) with clang under AddressSanitizer + UndefinedBehaviorSanitizer
# and libFuzzer in a build directory of its own, runs each for a bounded time on a seed corpus from
# the repository, and fails on any finding (crash, sanitizer report, leak, timeout, out of memory).
#
#   scripts/sanitize.sh             60 s per target, then the unit tests under the same sanitizers
#   scripts/sanitize.sh --short     5 s per target, no unit tests (what ctest's fuzz.sanitize_short runs)
#   options: --time S (seconds per target), --build-dir DIR (default build-sanitize/),
#            --standalone (the seeded mutation loop of tests/fuzz/standalone_driver.cpp instead
#            of libFuzzer), --no-unit-tests, --unit-tests, -j N (build jobs, default 2)
#
# Seeds: data/*.csv (first 4 KB) and the CSV regressions, deploy/*.pbtxt, generated UDP
# datagrams and MCAP files (fuzz_make_seeds), and every committed regression input in
# tests/fuzz/regressions/<target>/. A finding is written to <build-dir>/findings/<target>-*;
# reproduce with `<build-dir>/bin/<target> <that file>`, fix the cause, and commit the file
# to tests/fuzz/regressions/<target>/ so every later run replays it.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD="$ROOT/build-sanitize"
TIME=60
UNIT=1
ENGINE=libfuzzer
JOBS=2
usage() { sed -n '2,18p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --short) TIME=5; UNIT=0 ;;
    --time) TIME="$2"; shift ;;
    --build-dir) BUILD="$2"; shift ;;
    --standalone) ENGINE=standalone ;;
    --no-unit-tests) UNIT=0 ;;
    --unit-tests) UNIT=1 ;;
    -j) JOBS="$2"; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "sanitize.sh: unknown option '$1' (--help)" >&2; exit 2 ;;
  esac
  shift
done
[[ "$TIME" =~ ^[0-9]+$ && "$TIME" -ge 1 ]] || { echo "sanitize.sh: --time must be a whole number of seconds >= 1" >&2; exit 2; }

CXX=$(command -v clang++-14 || command -v clang++ || true)
[[ -n "$CXX" ]] || { echo "sanitize.sh: clang++ not found (apt-get install clang-14)" >&2; exit 2; }

SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
[[ "$ENGINE" == libfuzzer ]] && SAN="$SAN -fsanitize=fuzzer-no-link"
LAUNCHER=()
if command -v ccache >/dev/null; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

t_start=$(date +%s)
echo "== sanitize.sh: configure $BUILD ($ENGINE, $TIME s per target)"
# -O1 -g without NDEBUG: asserts stay on. No DDS (none of the fuzzed code needs it), no benchmarks.
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="$CXX" "${LAUNCHER[@]}" \
  -DCMAKE_CXX_FLAGS="$SAN" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DJOINTFLOW_BUILD_FUZZ=ON -DJOINTFLOW_FUZZ_ENGINE="$ENGINE" \
  -DJOINTFLOW_BUILD_DDS=OFF -DJOINTFLOW_BUILD_BENCH=OFF -DJOINTFLOW_BUILD_TESTS=ON >/dev/null

TARGETS=(fuzz_csv fuzz_config fuzz_udp fuzz_mcap)
echo "== build ${TARGETS[*]}"
cmake --build "$BUILD" -j "$JOBS" --target "${TARGETS[@]}" fuzz_make_seeds
t_built=$(date +%s)

# --- seed corpus (fresh each run, so a run depends only on the repository) ---
SEEDS="$BUILD/fuzz-seeds"
rm -rf "$SEEDS" "$BUILD/fuzz-work" "$BUILD/findings"
mkdir -p "$SEEDS"/{csv,config,udp,mcap} "$BUILD/findings"
for f in "$ROOT"/data/*.csv; do
  # fuzz_csv's first byte holds the reader options (0 = defaults: rad/s, m/s^2, repair, unit check).
  { printf '\0'; head -c 4096 "$f"; } > "$SEEDS/csv/$(basename "$f")"
done
cp "$ROOT"/deploy/*.pbtxt "$SEEDS/config/"
"$BUILD/bin/fuzz_make_seeds" "$SEEDS/udp" "$SEEDS/mcap"

declare -A MAXLEN=([fuzz_csv]=8192 [fuzz_config]=4096 [fuzz_udp]=2048 [fuzz_mcap]=16384)
fail=0
for t in "${TARGETS[@]}"; do
  short=${t#fuzz_}
  reg="$ROOT/tests/fuzz/regressions/$short"
  work="$BUILD/fuzz-work/$short"
  mkdir -p "$work"
  log="$BUILD/findings/$t.log"
  corpus=("$work" "$SEEDS/$short")  # libFuzzer adds new inputs to the first directory only
  [[ -d "$reg" ]] && corpus+=("$reg")
  echo "== $t: ${TIME} s (seeds: $(ls "$SEEDS/$short" | wc -l), regressions: $(ls "$reg" 2>/dev/null | wc -l))"
  if [[ "$ENGINE" == libfuzzer ]]; then
    # Every committed regression input first (one run each), then the timed campaign.
    if [[ -n "$(ls -A "$reg" 2>/dev/null)" ]] && ! "$BUILD/bin/$t" -runs=0 "$reg" >"$log.regressions" 2>&1; then
      echo "FAIL: $t crashes on a committed regression input:"; tail -40 "$log.regressions"; fail=1; continue
    fi
    if ! "$BUILD/bin/$t" -max_total_time="$TIME" -timeout=10 -rss_limit_mb=2048 \
         -max_len="${MAXLEN[$t]}" -print_final_stats=1 -artifact_prefix="$BUILD/findings/$t-" \
         "${corpus[@]}" >"$log" 2>&1; then
      echo "FAIL: $t found something (artifact in $BUILD/findings/):"; grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$log" | head -20
      tail -30 "$log"; fail=1; continue
    fi
    grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb" "$log" | tr '\n' ' '; echo
  else
    if ! timeout $((TIME + 60)) "$BUILD/bin/$t" -max_total_time="$TIME" -max_len="${MAXLEN[$t]}" \
         "${corpus[@]:1}" >"$log" 2>&1; then
      echo "FAIL: $t (standalone driver):"; tail -40 "$log"; fail=1; continue
    fi
    tail -1 "$log"
  fi
done
t_fuzzed=$(date +%s)

if [[ "$UNIT" == 1 && "$fail" == 0 ]]; then
  echo "== unit tests under ASan + UBSan"
  cmake --build "$BUILD" -j "$JOBS"
  (cd "$BUILD" && ASAN_OPTIONS=detect_leaks=1 ctest -L unit -j "$JOBS" --output-on-failure) || fail=1
fi
t_end=$(date +%s)
echo "== sanitize.sh: build $((t_built - t_start)) s, fuzz $((t_fuzzed - t_built)) s, total $((t_end - t_start)) s"
if [[ "$fail" != 0 ]]; then echo "sanitize.sh: FAILED"; exit 1; fi
echo "sanitize.sh: no findings"
