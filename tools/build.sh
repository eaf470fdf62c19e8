#!/usr/bin/env bash
# Configures (once) and builds sonarslam into build/ (Release). Fast when nothing changed.
set -euo pipefail
cd "$(dirname "$0")/.."

tools/install_deps.sh
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build --parallel "$(nproc)"
