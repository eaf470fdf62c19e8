#!/usr/bin/env bash
# Measures `sonarslam batch` on simulated logs: wall time with --jobs 1 and --jobs 2 (the
# speed-up), and peak memory (/usr/bin/time -v, maximum resident set size) against --jobs and
# against the number of logs.
#   tools/batch_scaling.sh [BUILD_DIR] [LOGS] [SCENARIO] [REPEATS]
# defaults: build, 20 logs, datasets/scenarios/poles.ini (565 steps each; seeds 1..LOGS), 1.
# With REPEATS > 1 the three batches run that many times, interleaved, and the shortest wall
# time of each is kept (the least disturbed by other work on the machine).
# Every batch runs with --force (no job is skipped) into a scratch folder under /tmp.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
logs="${2:-20}"
scenario="${3:-datasets/scenarios/poles.ini}"
repeats="${4:-1}"
sonarslam="$build/bin/sonarslam"
work="$(mktemp -d /tmp/sonarslam_batch_scaling.XXXXXX)"
trap 'rm -rf "$work"' EXIT

mkdir -p "$work/logs" "$work/half"
for seed in $(seq 1 "$logs"); do
  "$sonarslam" simulate --scenario "$scenario" --seed "$seed" --out "$work/logs/s$seed.rawlog" >/dev/null
  if (( seed <= logs / 2 )); then ln -s "$work/logs/s$seed.rawlog" "$work/half/s$seed.rawlog"; fi
done

# measure NAME INPUT JOBS: prints "NAME wall_s peak_MB cpu_s" (cpu = user + system time)
measure() {
  /usr/bin/time -v "$sonarslam" batch "$2" --out "$work/out_$1" --jobs "$3" --force \
    >/dev/null 2>"$work/time_$1"
  local wall peak
  wall=$(grep "Elapsed (wall clock)" "$work/time_$1" | awk '{print $NF}' |
         awk -F: '{ if (NF == 3) print $1 * 3600 + $2 * 60 + $3; else print $1 * 60 + $2 }')
  peak=$(grep "Maximum resident set size" "$work/time_$1" | awk '{print $NF}')
  cpu=$(grep -E "(User|System) time" "$work/time_$1" | awk '{s += $NF} END {print s}')
  printf '%s %.2f %.0f %.2f\n' "$1" "$wall" "$((peak / 1024))" "$cpu"
}

echo "scenario $scenario, $logs logs, $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
w1=1e9 w2=1e9 wh=1e9
for r in $(seq 1 "$repeats"); do
  read -r _ w m1 c1 < <(measure jobs1 "$work/logs" 1); w1=$(awk -v a="$w1" -v b="$w" 'BEGIN { print (b < a) ? b : a }')
  read -r _ w m2 c2 < <(measure jobs2 "$work/logs" 2); w2=$(awk -v a="$w2" -v b="$w" 'BEGIN { print (b < a) ? b : a }')
  read -r _ w mh ch < <(measure half2 "$work/half" 2); wh=$(awk -v a="$wh" -v b="$w" 'BEGIN { print (b < a) ? b : a }')
done
printf '%-18s %8s %8s %12s\n' run wall_s peak_MB "cpu_s (last)"
printf '%-18s %8s %8s %12s\n' "$logs logs, --jobs 1" "$w1" "$m1" "$c1"
printf '%-18s %8s %8s %12s\n' "$logs logs, --jobs 2" "$w2" "$m2" "$c2"
printf '%-18s %8s %8s %12s\n' "$((logs / 2)) logs, --jobs 2" "$wh" "$mh" "$ch"
echo "speed-up --jobs 2 / --jobs 1: $(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.2f", a / b }')x;" \
     "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
