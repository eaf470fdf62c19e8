#!/usr/bin/env bash
# Configures (once) and builds sonarslam into build/ (Release). Fast when nothing changed.
#   tools/build.sh              build/ (Release)
#   tools/build.sh --sanitize   build-sanitize/ (AddressSanitizer + UndefinedBehaviorSanitizer)
set -euo pipefail
cd "$(dirname "$0")/.."

dir=build
extra=()
if [[ "${1:-}" == "--sanitize" ]]; then
  dir=build-sanitize
  extra=(-DSONARSLAM_SANITIZE=ON)
fi

tools/install_deps.sh
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# Paths relative to the checkout, so that another clone (CI's) reuses the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
if [[ ! -f "$dir/build.ninja" ]]; then
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${extra[@]}"
fi
cmake --build "$dir" --parallel "$(nproc)"
