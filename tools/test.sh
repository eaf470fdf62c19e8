#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test with ctest (extra arguments go to ctest).
#   tools/test.sh [CTEST_ARGS...]             the Release build in build/
#   tools/test.sh --sanitize [CTEST_ARGS...]  the whole suite under AddressSanitizer and
#                                             UndefinedBehaviorSanitizer, in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ "${1:-}" == "--sanitize" ]]; then
  shift
  tools/build.sh --sanitize
  # MRPT, OpenCV and Ceres are not instrumented: container-overflow checks across their
  # boundaries report false positives, and LeakSanitizer reports their static allocations.
  export ASAN_OPTIONS="detect_container_overflow=0:detect_leaks=0:abort_on_error=1:${ASAN_OPTIONS:-}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
  ctest --test-dir build-sanitize --output-on-failure --parallel "$(nproc)" --timeout 1200 "$@"
  exit
fi
tools/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" "$@"
