#!/usr/bin/env bash
# install_and_build_example.sh <source dir> <build dir> <cmake> [<compiler flags>]
# Installs the build into a fresh prefix, builds examples/robot_loop against it (only
# find_package(sonarslam) and the prefix), runs it on poles and compares its poses with
# `sonarslam slam`'s ekf.tum, text for text (both write 9 decimals). Then the installed program
# with MRPT's stock peer (--baseline mrpt, a module it loads at run time from the prefix): the
# same ekf.tum and mrpt_stock.tum as the build tree's; a copy of the program away from the
# module fails with an error naming the file it looked for, and finds it through
# SONARSLAM_MRPT_PEER.
# The compiler flags (default none) are those the installed libraries need of their users: the
# sanitizer build's (tools/test.sh --sanitize), whose static libraries call ASan's run-time.
set -euo pipefail
source="$1" build="$2" cmake="$3" flags="${4:-}"
. "$(dirname "$0")/installed_headers_check.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/sonarslam_package_XXXXXX")
trap 'rm -rf "$work"' EXIT

"$cmake" --install "$build" --prefix "$work/prefix" > "$work/install.log"
check_installed_headers "$source" "$work/prefix/include"
test -f "$work/prefix/lib/cmake/sonarslam/sonarslamConfig.cmake"
test -f "$work/prefix/lib/cmake/sonarslam/sonarslamConfigVersion.cmake"
module="$work/prefix/lib/sonarslam/libsonarslam_mrpt_peer.so"
test -f "$module" || { echo "the stock peer's module is not installed at $module"; exit 1; }

# A clean configure: nothing of the build tree is visible, only the prefix.
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
"$cmake" -S "$source/examples/robot_loop" -B "$work/example" "${generator[@]}" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/example" > "$work/build.log" || { cat "$work/build.log"; exit 1; }

# The facade does not link sonarslam::io, whose allocation functions replace the global ones.
if nm -C "$work/example/robot_loop" | grep -q "sonarslam::io::AllocationLimit"; then
  echo "robot_loop got io's replacement of operator new (sonarslam::sonarslam links io)"; exit 1
fi
if readelf -d "$work/example/robot_loop" | grep -E '\(NEEDED\).*libmrpt-slam' > /dev/null; then
  echo "robot_loop has libmrpt-slam as NEEDED: the facade links MRPT's slam again"; exit 1
fi
"$work/example/robot_loop" "$source/datasets/poles.rawlog" > "$work/robot_loop.tum"
"$build/bin/sonarslam" slam --rawlog "$source/datasets/poles.rawlog" --out "$work/slam" \
  --baseline mrpt > /dev/null
steps=$(wc -l < "$work/robot_loop.tum")
if ! cmp -s "$work/robot_loop.tum" "$work/slam/ekf.tum"; then
  echo "robot_loop's poses differ from sonarslam slam's ekf.tum:"
  diff "$work/robot_loop.tum" "$work/slam/ekf.tum" | head -20
  exit 1
fi
echo "robot_loop: $steps poses, equal to sonarslam slam's ekf.tum"

# The installed program runs the peer from the prefix's module, as the build tree's does.
poles="$source/datasets/poles.rawlog"
"$work/prefix/bin/sonarslam" slam --rawlog "$poles" --out "$work/installed" --baseline mrpt > /dev/null
for f in ekf.tum mrpt_stock.tum; do
  cmp -s "$work/installed/$f" "$work/slam/$f" || { echo "installed sonarslam's $f differs from the build tree's"; exit 1; }
done

# Away from the module: an error naming where it looked, nothing written; found again through
# SONARSLAM_MRPT_PEER (only that file is tried when it is set).
mkdir -p "$work/alone/bin"
cp "$work/prefix/bin/sonarslam" "$work/alone/bin/"
expect_missing() {  # expect_missing <looked-for file> [env...]
  local looked="$1"
  shift
  local status=0
  env "$@" "$work/alone/bin/sonarslam" slam --rawlog "$poles" --out "$work/none" --baseline mrpt \
    > /dev/null 2> "$work/missing.err" || status=$?
  if [[ $status -ne 2 ]] || ! grep -qF "sonarslam: slam: " "$work/missing.err" \
     || ! grep -qF "$looked: cannot open shared object file" "$work/missing.err"; then
    echo "without the module: exit $status (expected 2), stderr:"; cat "$work/missing.err"; exit 1
  fi
  if [[ -e "$work/none" ]]; then echo "without the module, slam still wrote $work/none"; exit 1; fi
}
expect_missing "$work/nowhere/libsonarslam_mrpt_peer.so" SONARSLAM_MRPT_PEER="$work/nowhere/libsonarslam_mrpt_peer.so"
# Without the variable the last place tried is the configured prefix's: skip when it is there.
configured=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
if [[ ! -e "$configured/lib/sonarslam/libsonarslam_mrpt_peer.so" ]]; then
  expect_missing "$work/alone/lib/sonarslam/libsonarslam_mrpt_peer.so"
fi
SONARSLAM_MRPT_PEER="$module" "$work/alone/bin/sonarslam" slam --rawlog "$poles" --out "$work/alone/out" \
  --baseline mrpt > /dev/null
cmp -s "$work/alone/out/mrpt_stock.tum" "$work/slam/mrpt_stock.tum" \
  || { echo "with SONARSLAM_MRPT_PEER, mrpt_stock.tum differs from the build tree's"; exit 1; }
echo "installed sonarslam --baseline mrpt: the build tree's mrpt_stock.tum; missing module reported"
