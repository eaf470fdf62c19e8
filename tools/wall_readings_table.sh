#!/usr/bin/env bash
# The docs/ekf-slam.md table for `[slam] line_updates` and `jacobians` (section "Wall updates: readings
# or line features"). Each scenario's committed configuration runs three ways:
#   features, current          walls updated by line features at the current estimate
#                              (config/pioneer_p3dx.ini's; default.ini's before session 8);
#   readings, current          walls updated by the raw readings that hit them;
#   readings, first estimates  the same with first-estimates Jacobians (default.ini's since).
# Per scenario and way, over a range of seeds: EKF ATE (median / worst), robot-pose NEES mean
# (median / worst), EKF RPE per metre over the odometry's (median of the per-seed ratios, as
# the output-pose table), wall updates per run, on the Pioneer office loop the walls mapped
# (metrics.json walls.mapped, anchored / after the ATE's alignment), and the range scale error
# the filter estimated (median). Markdown on stdout, progress on stderr.
#
#   tools/wall_readings_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED] [SCENARIO...]
#   (defaults: build, 1, 10, pioneer_corridor pioneer_office home_like poles column office hall)
#
# Every run is `sonarslam simulate --scenario datasets/scenarios/S.ini --seed N` then
# `sonarslam slam --config C`. RAWLOG_CACHE=DIR keeps (and reuses) the simulated logs there.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
first="${2:-1}"
last="${3:-10}"
(( first >= 1 && last >= first )) || { echo "wall_readings_table.sh: bad seed range" >&2; exit 2; }
shift $(( $# < 3 ? $# : 3 ))
scenarios=("$@")
(( ${#scenarios[@]} )) || scenarios=(pioneer_corridor pioneer_office home_like poles column office hall)
cache="${RAWLOG_CACHE:-$work}"
mkdir -p "$cache"
ways=(features:current readings:current readings:first_estimates)

median() {  # median KEY FILES...: the median of the JSON KEY over the files, unrounded
  local key=$1; shift
  jq -s "[.[] | $key] | sort | ((.[(length-1)/2|floor] + .[length/2|floor]) / 2)" "$@"
}

echo "| scenario, seeds $first-$last | line_updates, jacobians | EKF ATE [m] median / worst |" \
     "NEES median / worst | EKF / odometry RPE | wall updates per run |" \
     "walls mapped (anchored / aligned) | range scale error |"
echo "|---|---|---|---|---|---|---|---|"
for scenario in "${scenarios[@]}"; do
  base="$(config_for "$scenario")"
  for way in "${ways[@]}"; do
    updates="${way%%:*}" jacobians="${way##*:}"
    # The committed configuration with both [slam] keys set (a config may inherit them).
    awk -v u="$updates" -v j="$jacobians" '/^(line_updates|jacobians) *=/ { next } { print }
      /^\[slam\]$/ { print "line_updates = " u; print "jacobians = " j }' "$base" > "$work/$way.ini"
    grep -q '^\[slam\]$' "$work/$way.ini" ||
      printf '[slam]\nline_updates = %s\njacobians = %s\n' "$updates" "$jacobians" >> "$work/$way.ini"
    for seed in $(seq "$first" "$last"); do
      rawlog="$cache/$scenario-$seed.rawlog"
      [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" \
        --seed "$seed" --out "$rawlog" >&2
      echo "wall_readings_table.sh: $scenario seed $seed, $updates, $jacobians" >&2
      "$sonarslam" slam --rawlog "$rawlog" --config "$work/$way.ini" --out "$work/$scenario-$seed-$way" \
        > /dev/null || { echo "wall_readings_table.sh: $scenario seed $seed ($way) failed" >&2; exit 1; }
    done
    files=("$work/$scenario"-*-"$way"/metrics.json)
    ratio="$(jq -s '[.[] | .rpe_per_m.ekf / .rpe_per_m.odometry] | sort |
                   ((.[(length-1)/2|floor] + .[length/2|floor]) / 2 * 100 | round / 100)' "${files[@]}")"
    walls="-"
    [[ $scenario == pioneer_office ]] &&
      walls="$(median .walls.mapped "${files[@]}") / $(median .walls.aligned.mapped "${files[@]}") of $(
        jq -r '.walls.aligned.mapped + (.walls.aligned.unmapped | length)' "${files[0]}")"
    scale="$(jq -s '[.[] | .range_scale_error.estimate] | sort |
                   ((.[(length-1)/2|floor] + .[length/2|floor]) / 2 * 100000 | round / 100000)' "${files[@]}")"
    echo "| $scenario | $updates, ${jacobians/_/ } | $(median_worst .ate_rmse_m.ekf 10000 "${files[@]}") |" \
         "$(median_worst .nees.mean 100 "${files[@]}") | $ratio | $(median .associations.line_updates "${files[@]}") |" \
         "$walls | $scale |"
  done
done
