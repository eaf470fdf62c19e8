#!/usr/bin/env bash
# install_and_build_example.sh <source dir> <build dir> <cmake>
# Installs the build into a fresh prefix, builds examples/robot_loop against it (only
# find_package(sonarslam) and the prefix), runs it on poles and compares its poses with
# `sonarslam slam`'s ekf.tum, text for text (both write 9 decimals).
set -euo pipefail
source="$1" build="$2" cmake="$3"
. "$(dirname "$0")/installed_headers_check.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/sonarslam_package_XXXXXX")
trap 'rm -rf "$work"' EXIT

"$cmake" --install "$build" --prefix "$work/prefix" > "$work/install.log"
check_installed_headers "$source" "$work/prefix/include"
test -f "$work/prefix/lib/cmake/sonarslam/sonarslamConfig.cmake"
test -f "$work/prefix/lib/cmake/sonarslam/sonarslamConfigVersion.cmake"

# A clean configure: nothing of the build tree is visible, only the prefix.
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
"$cmake" -S "$source/examples/robot_loop" -B "$work/example" "${generator[@]}" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/example" > "$work/build.log" || { cat "$work/build.log"; exit 1; }

# The facade does not link sonarslam::io, whose allocation functions replace the global ones.
if nm -C "$work/example/robot_loop" | grep -q "sonarslam::io::AllocationLimit"; then
  echo "robot_loop got io's replacement of operator new (sonarslam::sonarslam links io)"; exit 1
fi
"$work/example/robot_loop" "$source/datasets/poles.rawlog" > "$work/robot_loop.tum"
"$build/bin/sonarslam" slam --rawlog "$source/datasets/poles.rawlog" --out "$work/slam" > /dev/null
steps=$(wc -l < "$work/robot_loop.tum")
if ! cmp -s "$work/robot_loop.tum" "$work/slam/ekf.tum"; then
  echo "robot_loop's poses differ from sonarslam slam's ekf.tum:"
  diff "$work/robot_loop.tum" "$work/slam/ekf.tum" | head -20
  exit 1
fi
echo "robot_loop: $steps poses, equal to sonarslam slam's ekf.tum"
