#!/usr/bin/env bash
# Sets up (Debian packages), builds, and runs every test with ctest. Used by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
cd build
ctest --output-on-failure -j2 --timeout 600 "$@"
