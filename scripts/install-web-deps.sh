#!/usr/bin/env bash
# Installs the chart library of jointflow-webview (uPlot, exact version locked in
# clients/webview/package-lock.json) with `npm ci` into DEPS_DIR (default .deps/webview in the
# repository, git-ignored; the executable's default --assets points there, see
# clients/webview/CMakeLists.txt). Called by scripts/setup.sh and by the browser test.
# Idempotent: skipped when installed and the lock file is unchanged.
# Node.js/npm come with the machine image (Debian's npm package conflicts with it: not installed).
# Exit: 0 installed (or already there); 3 npm is missing or the registry cannot be reached (the
# web view then serves a page saying that the chart library is missing); 1 npm ci failed although
# the registry answers.
# Usage: scripts/install-web-deps.sh [DEPS_DIR]
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
src="$root/clients/webview"
deps="${1:-$root/.deps/webview}"
dist="$deps/node_modules/uplot/dist"

installed() {
  [ -f "$dist/uPlot.iife.min.js" ] && [ -f "$dist/uPlot.min.css" ] &&
    cmp -s "$src/package-lock.json" "$deps/package-lock.json"
}

if installed; then
  echo "web deps: uPlot already installed in $deps"
  exit 0
fi
if ! command -v npm >/dev/null 2>&1; then
  echo "web deps: WARNING: npm not found; uPlot is not installed (jointflow-webview will say the chart library is missing)"
  exit 3
fi
mkdir -p "$deps" || exit 1
cp "$src/package.json" "$src/package-lock.json" "$deps/" || exit 1
if ! timeout 300 npm ci --prefix "$deps" --no-audit --no-fund --ignore-scripts >"$deps/npm.log" 2>&1; then
  rm -f "$deps/package-lock.json"  # not installed: the next run tries again
  if ! timeout 30 npm ping >/dev/null 2>&1; then
    echo "web deps: WARNING: the npm registry cannot be reached; uPlot is not installed (see $deps/npm.log)"
    exit 3
  fi
  echo "web deps: ERROR: npm ci failed although the registry answers (see $deps/npm.log)"
  exit 1
fi
if ! installed; then
  echo "web deps: ERROR: npm ci succeeded but $dist lacks uPlot.iife.min.js / uPlot.min.css"
  exit 1
fi
echo "web deps: installed uPlot $(node -p "require('$deps/node_modules/uplot/package.json').version" 2>/dev/null) in $deps"
