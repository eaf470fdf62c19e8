#!/usr/bin/env bash
# The docs/ekf-slam.md updates-per-step table (issue 12 item 5): [slam] max_point_updates_per_step /
# max_line_updates_per_step at 1/1 (the paper's, the default), 2/2, 3/3 and 100/100 (every
# pairing) in each committed scenario's configuration (home_like and poles config/default.ini,
# the Pioneer scenarios and hall config/pioneer_p3dx.ini). Medians over seeds of `sonarslam
# slam`: EKF ATE, EKF and odometry RPE per metre, robot-pose NEES mean. Markdown on stdout.
#
#   tools/updates_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED] [LIMITS]
#   (defaults: build, 11, 20, "1 2 3 100")
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
first="${2:-11}"
last="${3:-20}"
limits="${4:-1 2 3 100}"

# with_limit CONFIG N OUT: CONFIG with both per-step limits set to N.
with_limit() {
  awk -v n="$2" '/^max_(point|line)_updates_per_step *=/ { next } { print }
       /^\[slam\]$/ { print "max_point_updates_per_step = " n; print "max_line_updates_per_step = " n }' \
    "$1" > "$3"
}
median() { jq -s "map($1) | sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end * $2 | round / $2"; }
echo "| scenario, seeds $first-$last, medians | updates per step (points / lines) | EKF ATE [m] | EKF RPE [m/m] | odometry RPE [m/m] | EKF / odometry RPE | NEES mean (3 dof) |"
echo "|---|---|---|---|---|---|---|"
for scenario in home_like poles pioneer_corridor pioneer_office hall; do
  # hall is driven by a Pioneer too (tools/hall_table.sh); config_for knows the pioneer_* only.
  config="$(config_for "$scenario")"
  [[ $scenario == hall ]] && config="$repo/config/pioneer_p3dx.ini"
  for seed in $(seq "$first" "$last"); do
    "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" --seed "$seed" \
      --out "$work/$scenario-$seed.rawlog" >&2
  done
  for n in $limits; do
    with_limit "$config" "$n" "$work/limit-$n.ini"
    m=()
    for seed in $(seq "$first" "$last"); do
      out="$work/$scenario-$n-$seed"
      "$sonarslam" slam --rawlog "$work/$scenario-$seed.rawlog" --config "$work/limit-$n.ini" \
        --out "$out" > /dev/null || { echo "updates_table.sh: $scenario seed $seed ($n) failed" >&2; exit 1; }
      m+=("$out/metrics.json")
    done
    s() { cat "${m[@]}" | median "$1" "$2"; }
    echo "| $scenario | $n / $n | $(s .ate_rmse_m.ekf 10000) | $(s .rpe_per_m.ekf 10000) | $(s .rpe_per_m.odometry 10000)" \
         "| $(s '.rpe_per_m.ekf / .rpe_per_m.odometry' 100) | $(s .nees.mean 100) |"
  done
done
