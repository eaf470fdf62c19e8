#!/usr/bin/env bash
# Issue 12's Monte-Carlo consistency goal with the defaults and after calibration: for each
# scenario, `sonarslam calibrate` fits [odometry_noise] on another log of it (seed 101, against
# its ground truth), then `sonarslam slam` runs every seed with the scenario's configuration
# (config_for) as it is and with those sections ([odometry_noise] and [slam]'s turn scale
# prior). Per scenario and configuration: the EKF ATE median, the median of the runs' EKF RPE
# over their odometry's, the robot-pose NEES median of the runs, and the Monte-Carlo NEES (each
# step's NEES averaged over the runs) against the 95 % band of such a mean. Markdown on stdout, progress
# and calibrate's tables on stderr.
#
#   tools/calibrated_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED] [SCENARIO...]
#   (defaults: build, 1, 10, home_like poles column office)
#
# GROWTH=random_walk (or linear) fits that form of the odometry noise (`calibrate --growth`);
# unset, each configuration's own.
#
# Every run is `sonarslam simulate --scenario datasets/scenarios/S.ini --seed N` then
# `sonarslam slam --config C`. RAWLOG_CACHE=DIR keeps (and reuses) the simulated logs there.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
seeds_and_cache "${2:-}" "${3:-}"
shift $(( $# < 3 ? $# : 3 ))
scenarios=("$@")
(( ${#scenarios[@]} )) || scenarios=(home_like poles column office)
calibration_seed=101
(( first > calibration_seed || last < calibration_seed )) ||
  { echo "$script_name: the seeds must leave out the calibration log's, $calibration_seed" >&2; exit 2; }

rawlog_of() {  # rawlog_of SCENARIO SEED: the simulated log (made once)
  local rawlog="$cache/$1-$2.rawlog"
  [[ -f "$rawlog" ]] ||
    "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$1.ini" --seed "$2" --out "$rawlog" >&2
  echo "$rawlog"
}

echo "**The EKF with the defaults and after \`sonarslam calibrate\`** ([odometry_noise] and the" \
     "turn scale prior fitted on seed $calibration_seed of the same scenario against its truth${GROWTH:+, growth = $GROWTH})," \
     "seeds $first-$last: EKF ATE median, RPE over the odometry's (median of the runs), robot-pose" \
     "NEES median of the runs, Monte-Carlo NEES (share of the steps inside its band)"
echo
echo "| scenario | ATE [mm], default | ATE [mm], calibrated | RPE / odometry's, default | RPE / odometry's, calibrated | NEES median, default | NEES median, calibrated | Monte-Carlo NEES, default | Monte-Carlo NEES, calibrated | 95 % band |"
echo "|---|---|---|---|---|---|---|---|---|---|"
declare -A mc
for scenario in "${scenarios[@]}"; do
  [[ -f "$repo/datasets/scenarios/$scenario.ini" ]] ||
    { echo "$script_name: no scenario datasets/scenarios/$scenario.ini" >&2; exit 2; }
  cp "$(config_for "$scenario")" "$work/$scenario-default.ini"
  echo "$script_name: $scenario: calibrating on seed $calibration_seed" >&2
  calibrated_config "$work/$scenario-default.ini" "$(rawlog_of "$scenario" $calibration_seed)" \
    "$work/$scenario-calibrated.ini" "${GROWTH:-}"
  row="| $scenario |"
  for config in default calibrated; do
    for seed in $(seq "$first" "$last"); do
      echo "$script_name: $scenario seed $seed ($config)" >&2
      "$sonarslam" slam --rawlog "$(rawlog_of "$scenario" "$seed")" --config "$work/$scenario-$config.ini" \
        --out "$work/$scenario-$seed-$config" > /dev/null ||
        { echo "$script_name: $scenario seed $seed ($config) failed" >&2; exit 1; }
    done
    IFS=, read -r mean inside lo hi <<<"$(monte_carlo_figures "$work/$scenario"-*-"$config"/nees.csv)"
    mc[$config]="$mean ($inside)"
    band="$lo-$hi"
  done
  ate() { median_worst ".ate_rmse_m.ekf * 1000" 10 "$work/$scenario"-*-"$1"/metrics.json | sed 's| / .*||'; }
  rpe() { median_worst ".rpe_per_m.ekf / .rpe_per_m.odometry" 100 "$work/$scenario"-*-"$1"/metrics.json | sed 's| / .*||'; }
  nees() { median_worst .nees.mean 100 "$work/$scenario"-*-"$1"/metrics.json | sed 's| / .*||'; }
  row+=" $(ate default) | $(ate calibrated) | $(rpe default) | $(rpe calibrated) | $(nees default) | $(nees calibrated) |"
  row+=" ${mc[default]} | ${mc[calibrated]} | $band |"
  echo "$row"
done
