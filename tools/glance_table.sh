#!/usr/bin/env bash
# The README's "Results at a glance": every committed scenario through `sonarslam slam
# --baseline mrpt` with the configuration its ring needs (config_for: config/default.ini, the
# Pioneers and the hall config/pioneer_p3dx.ini), as it ships, nothing calibrated. Per
# scenario, medians over the seeds: the ATE of the odometry, the EKF, the navigation output pose
# and MRPT's stock EKF-SLAM peer; the EKF's and the output pose's RPE per metre over the
# odometry's (median of the runs' ratios); the Monte-Carlo robot-pose NEES (each step's NEES
# averaged over the runs, then over the steps) against the 95 % band of such a mean; the map's
# points and lines. Markdown on stdout, progress on stderr.
#
#   tools/glance_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED] [SCENARIO...]
#   (defaults: build, 1, 10, every scenario in datasets/scenarios/, the 16-rings first)
#
# Every run is `sonarslam simulate --scenario datasets/scenarios/S.ini --seed N` then
# `sonarslam slam --config C --baseline mrpt`. RAWLOG_CACHE=DIR keeps (and reuses) the logs.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
seeds_and_cache "${2:-}" "${3:-}"
shift $(( $# < 3 ? $# : 3 ))
scenarios=("$@")
if (( ${#scenarios[@]} == 0 )); then
  # The 16-rings, then the Pioneers, then any other scenario.
  scenarios=(home_like poles column office pioneer_corridor pioneer_office hall)
  for file in "$repo"/datasets/scenarios/*.ini; do
    name="$(basename "$file" .ini)"
    [[ " ${scenarios[*]} " == *" $name "* ]] || scenarios+=("$name")
  done
fi

echo "| scenario, seeds $first-$last (config) | odometry ATE [mm] | EKF ATE [mm] | output pose ATE [mm] | MRPT stock ATE [mm] | EKF RPE / odometry's | output RPE / odometry's | Monte-Carlo NEES (95 % band) | points / lines |"
echo "|---|---|---|---|---|---|---|---|---|"
for scenario in "${scenarios[@]}"; do
  [[ -f "$repo/datasets/scenarios/$scenario.ini" ]] ||
    { echo "$script_name: no scenario datasets/scenarios/$scenario.ini" >&2; exit 2; }
  config="$(config_for "$scenario")"
  files=() nees=()
  for seed in $(seq "$first" "$last"); do
    rawlog="$cache/$scenario-$seed.rawlog"
    [[ -f "$rawlog" ]] ||
      "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" --seed "$seed" --out "$rawlog" >&2
    echo "$script_name: $scenario seed $seed" >&2
    out="$work/$scenario-$seed"
    "$sonarslam" slam --rawlog "$rawlog" --config "$config" --baseline mrpt --out "$out" > /dev/null ||
      { echo "$script_name: $scenario seed $seed failed" >&2; exit 1; }
    files+=("$out/metrics.json") nees+=("$out/nees.csv")
  done
  median() { median_worst "$1" "$2" "${files[@]}" | sed 's| / .*||'; }
  IFS=, read -r mc _ lo hi <<<"$(monte_carlo_figures "${nees[@]}")"
  echo "| $scenario ($(basename "$config")) | $(median '.ate_rmse_m.odometry * 1000' 10) | $(median '.ate_rmse_m.ekf * 1000' 10) |" \
       "$(median '.ate_rmse_m.output * 1000' 10) | $(median '.ate_rmse_m.mrpt_stock * 1000' 10) |" \
       "$(median '.rpe_per_m.ekf / .rpe_per_m.odometry' 100) | $(median '.rpe_per_m.output / .rpe_per_m.odometry' 100) |" \
       "$mc ($lo-$hi) | $(median .landmarks.points 1) / $(median .landmarks.lines 1) |"
done
