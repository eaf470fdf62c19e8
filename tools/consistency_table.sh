#!/usr/bin/env bash
# The docs/ekf-slam.md consistency table: the EKF with jacobians = current (standard EKF) against
# jacobians = first_estimates (FEJ-EKF), per seed, on home_like (config/default.ini) and
# pioneer_office (config/pioneer_p3dx.ini): robot-pose NEES mean (3 dof), EKF ATE and RPE, and the
# Monte-Carlo NEES (each step's NEES averaged over the seeds, against the 95 % interval of a
# mean of that many chi-square(3) values).
#
#   tools/consistency_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED]   (defaults: build, 11, 20)
#
# Seeds 1-10 are the tuning seeds, 11-20 the held-out ones. Every run is `sonarslam simulate
# --seed N` then `sonarslam slam --config C` with C the scenario's configuration and its
# [slam] jacobians set; RAWLOG_CACHE=DIR keeps (and reuses) the simulated logs there.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
first="${2:-11}"
last="${3:-20}"
(( first >= 1 && last >= first )) || { echo "consistency_table.sh: bad seed range" >&2; exit 2; }
cache="${RAWLOG_CACHE:-$work}"
mkdir -p "$cache"

# with_jacobians CONFIG WHERE OUT: CONFIG with [slam] jacobians = WHERE.
with_jacobians() {
  awk -v where="$2" '/^jacobians *=/ { next } { print } /^\[slam\]$/ { print "jacobians = " where }' \
    "$1" > "$3"
}

for scenario in home_like pioneer_office; do
  config="$(config_for "$scenario")"
  for where in current first_estimates; do with_jacobians "$config" "$where" "$work/$scenario-$where.ini"; done
  for seed in $(seq "$first" "$last"); do
    rawlog="$cache/$scenario-$seed.rawlog"
    [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" \
                            --seed "$seed" --out "$rawlog" >&2
    for where in current first_estimates; do
      "$sonarslam" slam --rawlog "$rawlog" --config "$work/$scenario-$where.ini" \
        --out "$work/$scenario-$seed-$where" > /dev/null ||
        { echo "consistency_table.sh: $scenario seed $seed ($where) failed" >&2; exit 1; }
    done
  done
done

r() { jq -r "$1 * $2 | round / $2" "$3"; }
for scenario in home_like pioneer_office; do
  echo
  echo "**$scenario, seeds $first-$last**: robot-pose NEES mean (3 dof; one run's 95 % band" \
       "$(r .nees.lower_bound_95 100 "$work/$scenario-$first-current/metrics.json")-$(r .nees.upper_bound_95 100 "$work/$scenario-$first-current/metrics.json")), EKF ATE and RPE"
  echo
  echo "| seed | NEES, current | NEES, FEJ | ATE [m], current | ATE [m], FEJ | RPE [m/m], current | RPE [m/m], FEJ | odometry ATE [m] | odometry RPE [m/m] |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for seed in $(seq "$first" "$last"); do
    c="$work/$scenario-$seed-current/metrics.json"; f="$work/$scenario-$seed-first_estimates/metrics.json"
    echo "| $seed | $(r .nees.mean 100 "$c") | $(r .nees.mean 100 "$f") | $(r .ate_rmse_m.ekf 1000 "$c")" \
         "| $(r .ate_rmse_m.ekf 1000 "$f") | $(r .rpe_per_m.ekf 1000 "$c") | $(r .rpe_per_m.ekf 1000 "$f")" \
         "| $(r .ate_rmse_m.odometry 1000 "$c") | $(r .rpe_per_m.odometry 1000 "$c") |"
  done
  row="| median / worst |"
  for where in current first_estimates; do
    row+=" $(median_worst .nees.mean 100 "$work/$scenario"-*-"$where"/metrics.json) |"
  done
  for key in ate_rmse_m.ekf rpe_per_m.ekf; do
    for where in current first_estimates; do
      row+=" $(median_worst ".$key" 1000 "$work/$scenario"-*-"$where"/metrics.json) |"
    done
  done
  row+=" $(median_worst .ate_rmse_m.odometry 1000 "$work/$scenario"-*-current/metrics.json) |"
  row+=" $(median_worst .rpe_per_m.odometry 1000 "$work/$scenario"-*-current/metrics.json) |"
  echo "$row"
  for where in current first_estimates; do
    monte_carlo_nees "$where" "$work/$scenario"-*-"$where"/nees.csv
  done
done
