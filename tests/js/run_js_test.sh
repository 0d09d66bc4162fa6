#!/usr/bin/env bash
# Runs the independent reader check: installs @mcap/core and protobufjs (versions locked in
# package-lock.json) into DEPS_DIR if they are not there yet, writes a recording with the C++
# generator, and reads it back with check_recording.cjs. Then the other direction: the recording is
# rewritten by @mcap/core's writer (with an attachment, extra metadata and private-opcode records;
# write_foreign_recording.cjs), and the project's own reader (jointflow-record info/export) must
# read those files as complete and export exactly what it exports from the original.
# Exit 77 (ctest SKIP) only when the npm registry cannot be reached and the packages are missing.
# usage: run_js_test.sh SOURCE_DIR DEPS_DIR GENERATOR WORK_DIR JOINTFLOW_RECORD
set -euo pipefail
src=$1 deps=$2 gen=$3 work=$4 record=$5

installed() {
  [ -f "$deps/node_modules/@mcap/core/package.json" ] && [ -f "$deps/node_modules/protobufjs/package.json" ] &&
    cmp -s "$src/package-lock.json" "$deps/package-lock.json"
}

if ! installed; then
  mkdir -p "$deps"
  cp "$src/package.json" "$src/package-lock.json" "$deps/"
  if ! timeout 300 npm ci --prefix "$deps" --no-audit --no-fund --ignore-scripts >"$deps/npm.log" 2>&1; then
    if ! timeout 30 npm ping >/dev/null 2>&1; then
      echo "SKIP: the npm registry cannot be reached, so @mcap/core and protobufjs cannot be installed" \
           "(see $deps/npm.log)"
      exit 77
    fi
    echo "FAIL: npm ci failed although the registry answers:"
    cat "$deps/npm.log"
    exit 1
  fi
fi

mkdir -p "$work"
"$gen" "$work/reference.mcap" "$work/reference.json"
node "$src/check_recording.cjs" "$deps" "$work/reference.mcap" "$work/reference.json"

# Foreign writer -> our reader.
node "$src/write_foreign_recording.cjs" "$deps" "$work/reference.mcap" "$work/foreign_chunked.mcap" \
  "$work/foreign_plain.mcap"
"$record" export "$work/reference.mcap" --csv "$work/reference.csv" --angles "$work/reference_angles.csv" \
  --joint knee >/dev/null
for f in foreign_chunked foreign_plain; do
  "$record" info "$work/$f.mcap" >"$work/$f.info"
  if ! grep -Eq '^file: .*, complete\)$' "$work/$f.info" || ! grep -q 'data section CRC ok' "$work/$f.info"; then
    echo "FAIL: jointflow-record info does not see $f.mcap as complete and intact:"
    cat "$work/$f.info"
    exit 1
  fi
  "$record" export "$work/$f.mcap" --csv "$work/$f.csv" --angles "$work/${f}_angles.csv" --joint knee >/dev/null
  cmp "$work/reference.csv" "$work/$f.csv"
  cmp "$work/reference_angles.csv" "$work/${f}_angles.csv"
  echo "ok: $f.mcap (written by @mcap/core) reads as complete and exports the same CSVs as the original"
done
