#!/usr/bin/env bash
# Fuzzes the readers with libFuzzer: tools/fuzz.sh SECONDS [TARGET...]
#
# Builds tests/fuzz with clang, AddressSanitizer and UndefinedBehaviorSanitizer into
# build-fuzz/ (cmake -DSONARSLAM_FUZZ=ON) and runs every target (or the ones named: rawlog
# options scenario text_log map_json associations_csv features_csv) for SECONDS each. Each
# target starts from its seed corpus (tests/fuzz/corpus/<target>) and its regression inputs
# (tests/fuzz/regressions/<target>); the inputs libFuzzer finds interesting are kept in
# build-fuzz/fuzz-corpus/<target> for the next run. A crash, sanitizer report, undocumented
# exception, timeout (10 s an input) or out-of-memory (2 GB) is saved under
# build-fuzz/fuzz-crashes/<target>/; the script prints each and exits 1 when there is one.
# Replay one with: build-fuzz/bin/fuzz_<target> FILE. Fuzz-only packages (clang and its
# libFuzzer runtime) are installed here when missing; JOBS (default 2) caps the build's jobs.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -lt 1 ] || ! [[ "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: tools/fuzz.sh SECONDS [TARGET...]" >&2
  exit 2
fi
seconds=$1
shift
all_targets=(rawlog options scenario text_log map_json associations_csv features_csv)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=("${all_targets[@]}"); fi

# Plus the fuzz-only packages: clang and its libFuzzer runtime.
tools/install_deps.sh clang libclang-rt-14-dev

build=build-fuzz
if [ ! -f "$build/build.ninja" ]; then
  # -O1 and line tables only: the instrumented MRPT-, Eigen- and Ceres-heavy sources compile
  # much faster than with -O2 -g; assertions stay on (no NDEBUG), stack traces keep lines.
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DSONARSLAM_FUZZ=ON
fi
exes=()
for t in "${targets[@]}"; do exes+=("fuzz_$t"); done
cmake --build "$build" -j "${JOBS:-2}" --target "${exes[@]}"

# UBSan reports are crashes (the build also has -fno-sanitize-recover=all).
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"

failed=()
summary=()
for t in "${targets[@]}"; do
  work="$build/fuzz-corpus/$t"
  crashes="$build/fuzz-crashes/$t"
  log="$build/fuzz-logs/$t.log"
  mkdir -p "$work" "$crashes" "$(dirname "$log")"
  seeds=("tests/fuzz/corpus/$t")
  if [ -d "tests/fuzz/regressions/$t" ]; then seeds+=("tests/fuzz/regressions/$t"); fi
  echo "fuzz.sh: $t for $seconds s (log: $log)"
  status=0
  "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$crashes/" "$work" "${seeds[@]}" >"$log" 2>&1 || status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  summary+=("$t: ${execs:-?} executions in $seconds s, exit status $status")
  if [ "$status" -ne 0 ]; then
    failed+=("$t")
    grep -E '^==[0-9]+==ERROR|runtime error|deadly signal|Test unit written|ERROR: libFuzzer' "$log" | head -5 || true
  fi
done

echo
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in: ${failed[*]} (inputs under $build/fuzz-crashes/, logs under $build/fuzz-logs/)"
  exit 1
fi
echo "fuzz.sh: no findings"
