#!/usr/bin/env bash
# Configure and build jointflow into build/ (Release). Idempotent: re-running only rebuilds changes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
