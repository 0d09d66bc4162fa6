#!/usr/bin/env bash
# Installs the Debian packages jointflow needs, skipping those already present (idempotent).
# Usage: scripts/setup.sh            (build deps only)
#        JOINTFLOW_EXTRA_PKGS="chromium" scripts/setup.sh
set -euo pipefail
PKGS=(cmake g++ make pkg-config
      libeigen3-dev libgtest-dev libbenchmark-dev
      libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
      libprotobuf-dev protobuf-compiler libspdlog-dev libfmt-dev libcli11-dev
      libcpp-httplib-dev zlib1g-dev nodejs npm chromium openssl iproute2 procps)
# shellcheck disable=SC2206
PKGS+=(${JOINTFLOW_EXTRA_PKGS:-})
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
