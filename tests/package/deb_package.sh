#!/usr/bin/env bash
# deb_package.sh <source dir> <build dir>
# Builds the Debian package with cpack and checks it: the public headers (no internal or test
# header), the libraries, the CMake package, the program and the stock peer's run-time module
# are in it, and Depends names the development packages the static libraries need and the
# run-time package of libmrpt-slam, which the module alone links.
set -euo pipefail
source="$1" build="$2"
. "$(dirname "$0")/installed_headers_check.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/sonarslam_deb_XXXXXX")
trap 'rm -rf "$work"' EXIT

(cd "$build" && cpack -G DEB -B "$work/out" > "$work/cpack.log") || { cat "$work/cpack.log"; exit 1; }
deb=$(find "$work/out" -maxdepth 1 -name 'sonarslam_*.deb')
test -n "$deb"
dpkg-deb -x "$deb" "$work/root"
check_installed_headers "$source" "$work/root/usr/include"
for f in usr/bin/sonarslam usr/share/sonarslam/default.ini; do
  test -e "$work/root/$f" || { echo "missing from the package: $f"; exit 1; }
done
# The libraries and the CMake package under usr/lib (or its multiarch folder).
for f in libsonarslam_facade.a libsonarslam_core.a cmake/sonarslam/sonarslamConfig.cmake \
         cmake/sonarslam/sonarslamTargets.cmake sonarslam/libsonarslam_mrpt_peer.so; do
  find "$work/root/usr/lib" -path "*/$f" | grep -q . || { echo "missing from the package: $f"; exit 1; }
done
# The packaged program loads the module from where the package puts it (relative to usr/bin).
SONARSLAM_MRPT_PEER= "$work/root/usr/bin/sonarslam" slam --rawlog "$source/datasets/poles.rawlog" \
  --out "$work/slam" --baseline mrpt > /dev/null
test -s "$work/slam/mrpt_stock.tum" || { echo "the packaged sonarslam wrote no mrpt_stock.tum"; exit 1; }
if dpkg-deb -c "$deb" | grep -Ei 'gtest|/tests?/|bench_|_test'; then
  echo "the package holds test files"; exit 1
fi
depends=$(dpkg-deb -f "$deb" Depends)
for p in libmrpt-obs-dev libmrpt-opengl-dev libeigen3-dev libceres-dev libopencv-dev \
         nlohmann-json3-dev libmrpt-slam2.5; do
  [[ "$depends" == *"$p"* ]] || { echo "Depends lacks $p: $depends"; exit 1; }
done
echo "$(basename "$deb"): $(dpkg-deb -c "$deb" | wc -l) entries; Depends: $depends"
