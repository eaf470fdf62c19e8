#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the whole pipeline (detect, slam, smooth,
# report) on the bundled home_like dataset with the default configuration, and prints where the
# results are.
set -euo pipefail
cd "$(dirname "$0")/.."

tools/build.sh
out=results/home_like
build/bin/sonarslam run datasets/home_like.rawlog --config config/default.ini --baseline --out "$out"
echo
echo "Results are in $out/: open $out/report.html (or read $out/report.md)"
