#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs sonarslam on the bundled default dataset
# and prints where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."

tools/build.sh
out=results/home_like
mkdir -p "$out"
build/bin/sonarslam simulate --scenario datasets/scenarios/home_like.ini --out "$out/home_like.rawlog"
build/bin/sonarslam info "$out/home_like.rawlog" | tee "$out/info.txt"
echo
echo "Results are in $out/ (home_like.rawlog, info.txt)"
