#!/usr/bin/env bash
# Installs the Debian packages jointflow needs, skipping those already present (idempotent).
# Required packages must install; optional ones (only some tests use them, and those tests skip
# with a message when their tool is absent) are attempted and reported.
# Node.js/npm come with the machine image (the npm-based MCAP reader test uses them); Debian's
# npm package conflicts with that Node.js, so it is not installed here.
# Last, the web view's chart library (uPlot, from npm) is installed by scripts/install-web-deps.sh
# (idempotent; only a warning when npm or the registry is unavailable).
set -euo pipefail
REQUIRED=(cmake g++ make pkg-config
      libeigen3-dev libgtest-dev libbenchmark-dev
      libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
      libprotobuf-dev protobuf-compiler libspdlog-dev libfmt-dev libcli11-dev zlib1g-dev
      libcpp-httplib-dev python3 procps
      pybind11-dev python3-dev python3-numpy  # the jointflow Python module (clients/python)
      libwebsocketpp-dev libasio-dev)         # jointflow-foxglove (clients/foxglove)
OPTIONAL=(chromium iproute2 openssl gdb)  # iproute2: two-node test (network namespaces); openssl: security test;
                                          # gdb: the integration harness prints a hung process's thread stacks

missing_of() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
mapfile -t req < <(missing_of "${REQUIRED[@]}")
mapfile -t opt < <(missing_of "${OPTIONAL[@]}")
if [ ${#req[@]} -eq 0 ] && [ ${#opt[@]} -eq 0 ]; then
  echo "setup: all packages present"
else
  $SUDO apt-get update -qq
  if [ ${#req[@]} -gt 0 ]; then
    echo "setup: installing ${req[*]}"
    $SUDO apt-get install -y -qq --no-install-recommends "${req[@]}"
  fi
  if [ ${#opt[@]} -gt 0 ]; then
    echo "setup: installing optional ${opt[*]}"
    $SUDO apt-get install -y -qq --no-install-recommends "${opt[@]}" ||
      echo "setup: WARNING: optional packages ${opt[*]} could not be installed; their tests will skip"
  fi
fi
bash "$(dirname "$0")/install-web-deps.sh" ||
  echo "setup: WARNING: uPlot (web view chart library) not installed; jointflow-webview will say so, its test will skip or fail"
