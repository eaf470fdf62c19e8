#!/usr/bin/env bash
# Installs the Debian packages sonarslam needs, only those that are missing.
# Idempotent: when everything is present it only checks, and takes about a second.
#   tools/install_deps.sh [PACKAGE...]   also the packages named (tools/fuzz.sh: clang)
set -euo pipefail

packages=(
  g++ cmake ninja-build ccache pkg-config
  libmrpt-dev mrpt-apps            # MRPT 2.5 and its tools (rawlog-edit, kf-slam: real clients in tests)
  libeigen3-dev libceres-dev libopencv-dev libboost-dev zlib1g-dev
  libcli11-dev nlohmann-json3-dev jq   # jq: the table scripts read metrics with it
  libgtest-dev libgmock-dev libbenchmark-dev
  parallel                         # GNU parallel: batch shards locally and across hosts (tests, README)
  "$@"
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "sonarslam: installing missing Debian packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
