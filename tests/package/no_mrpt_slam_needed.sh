#!/usr/bin/env bash
# no_mrpt_slam_needed.sh <module> <program>...
# libmrpt-slam brings about 140 shared libraries (Qt, ffmpeg, GStreamer, ...) that cost every
# process a few tenths of a second to load; only the run-time module of MRPT's stock EKF-SLAM
# peer may link it (src/slam/mrpt_stock_filter.h). Fails when a program has it as NEEDED
# (readelf -d) or anywhere in its loaded closure (ldd), and checks on the module that both
# checks do see it where it is linked.
set -euo pipefail
module="$1"
shift
needs_mrpt_slam() { readelf -d "$1" | grep -E '\(NEEDED\).*libmrpt-slam\.so' > /dev/null; }
loads_mrpt_slam() { ldd "$1" | grep -E '^\s*libmrpt-slam\.so' > /dev/null; }

needs_mrpt_slam "$module" || { echo "$module: libmrpt-slam is not NEEDED: the check sees nothing"; exit 1; }
loads_mrpt_slam "$module" || { echo "$module: ldd lists no libmrpt-slam: the check sees nothing"; exit 1; }
for program in "$@"; do
  if needs_mrpt_slam "$program"; then
    echo "$program has libmrpt-slam as NEEDED (readelf -d): a library it links uses MRPT's slam again"
    exit 1
  fi
  if loads_mrpt_slam "$program"; then
    echo "$program loads libmrpt-slam through another library:"
    ldd "$program" | grep libmrpt-slam
    exit 1
  fi
  echo "$(basename "$program"): no libmrpt-slam; $(ldd "$program" | wc -l) shared libraries (ldd)"
done
