#!/usr/bin/env bash
# The docs/ekf-slam.md table for the scenario nobody tunes on (datasets/scenarios/office.ini; issue 12's
# consistency goal): the EKF with config/default.ini as it is, with the [odometry_noise] section
# and turn scale prior that `sonarslam calibrate` fits on another log of the same scenario (seed
# 101, against its ground truth), and with its walls written about the start position ([slam]
# wall_anchor = start).
# Per seed: robot-pose NEES mean (3 dof), EKF ATE and RPE, odometry's; then
# the Monte-Carlo NEES of each configuration. Markdown on stdout, progress on stderr.
#
#   tools/untuned_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED]   (defaults: build, 1, 10)
#
# Every run is `sonarslam simulate --scenario datasets/scenarios/office.ini --seed N` then
# `sonarslam slam --config C`. RAWLOG_CACHE=DIR keeps (and reuses) the simulated logs there.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
seeds_and_cache "${2:-}" "${3:-}"
scenario="$repo/datasets/scenarios/office.ini"
calibration_seed=101

rawlog_of() {  # rawlog_of SEED: the simulated log of that seed (made once)
  local rawlog="$cache/office-$1.rawlog"
  [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$scenario" --seed "$1" --out "$rawlog" >&2
  echo "$rawlog"
}

# The calibrated configuration: default.ini with the sections calibrate fits ([odometry_noise],
# [slam]'s turn scale prior).
calibrated_config "$repo/config/default.ini" "$(rawlog_of $calibration_seed)" "$work/calibrated.ini"
cp "$repo/config/default.ini" "$work/default.ini"
# Walls written about the start position, as before session 18 ([slam] wall_anchor).
awk '/^wall_anchor *=/ { next } { print } /^\[slam\]$/ { print "wall_anchor = start" }' \
  "$repo/config/default.ini" > "$work/walls_about_start.ini"
configs=(default calibrated walls_about_start)

for seed in $(seq "$first" "$last"); do
  for config in "${configs[@]}"; do
    "$sonarslam" slam --rawlog "$(rawlog_of "$seed")" --config "$work/$config.ini" \
      --out "$work/office-$seed-$config" > /dev/null ||
      { echo "untuned_table.sh: seed $seed ($config) failed" >&2; exit 1; }
  done
done

r() { jq -r "$1 * $2 | round / $2" "$3"; }
m="$work/office-$first-default/metrics.json"
echo "**office (never tuned on), seeds $first-$last**: robot-pose NEES mean (3 dof; one run's 95 %" \
     "band $(r .nees.lower_bound_95 100 "$m")-$(r .nees.upper_bound_95 100 "$m")), EKF ATE and RPE;" \
     "calibrated: [odometry_noise] and the turn scale prior from \`sonarslam calibrate\` on seed $calibration_seed"
echo
header="| seed |"; rule="|---|"
for key in NEES "ATE [m]" "RPE [m/m]"; do
  for config in "${configs[@]}"; do header+=" $key, ${config//_/ } |"; rule+="---|"; done
done
echo "$header odometry ATE [m] | odometry RPE [m/m] |"
echo "$rule---|---|"
row_of() {  # row_of LABEL FUNCTION: a table row, FUNCTION KEY SCALE CONFIG giving each cell
  local row="| $1 |"
  for key in nees.mean ate_rmse_m.ekf rpe_per_m.ekf; do
    scale=1000; [[ $key == nees.mean ]] && scale=100
    for config in "${configs[@]}"; do row+=" $($2 ".$key" "$scale" "$config") |"; done
  done
  row+=" $($2 .ate_rmse_m.odometry 1000 default) | $($2 .rpe_per_m.odometry 1000 default) |"
  echo "$row"
}
for seed in $(seq "$first" "$last"); do
  cell() { r "$1" "$2" "$work/office-$seed-$3/metrics.json"; }
  row_of "$seed" cell
done
summary() { median_worst "$1" "$2" "$work"/office-*-"$3"/metrics.json; }
row_of "median / worst" summary
for config in "${configs[@]}"; do
  monte_carlo_nees "$config" "$work"/office-*-"$config"/nees.csv
done
echo
echo "The calibrated section:"
echo
echo '```'
grep -v '^;' "$work/calibrated.ini.noise.ini"
echo '```'
