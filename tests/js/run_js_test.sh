#!/usr/bin/env bash
# Runs the independent reader check: installs @mcap/core and protobufjs (versions locked in
# package-lock.json) into DEPS_DIR if they are not there yet, writes a recording with the C++
# generator, and reads it back with check_recording.cjs.
# Exit 77 (ctest SKIP) only when the npm registry cannot be reached and the packages are missing.
# usage: run_js_test.sh SOURCE_DIR DEPS_DIR GENERATOR WORK_DIR
set -euo pipefail
src=$1 deps=$2 gen=$3 work=$4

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
