#!/usr/bin/env bash
# The README's table for `[slam] line_updates` (section "Wall updates: readings or motion
# lines"): each scenario's committed configuration as it is (line_updates = features) against
# the same with line_updates = readings, over a range of seeds. Per scenario and mode: EKF ATE
# (median / worst), robot-pose NEES mean (median / worst), EKF RPE per metre over the
# odometry's (median of the per-seed ratios, as the output-pose table), wall updates per run,
# and on the Pioneer office loop the walls mapped (metrics.json walls.mapped, anchored / after
# the ATE's alignment), and the range scale error the filter estimated (median of the runs).
# Markdown on stdout, progress on stderr.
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
modes=(features readings)

echo "| scenario, seeds $first-$last | line_updates | EKF ATE [m] median / worst | NEES median / worst |" \
     "EKF / odometry RPE | wall updates per run | walls mapped (anchored / aligned) | range scale error |"
echo "|---|---|---|---|---|---|---|---|"
for scenario in "${scenarios[@]}"; do
  base="$(config_for "$scenario")"
  for mode in "${modes[@]}"; do
    # The committed configuration with its [slam] line_updates set (a config may inherit it).
    awk -v mode="$mode" '/^line_updates *=/ { next } { print } /^\[slam\]$/ { print "line_updates = " mode }' \
      "$base" > "$work/$mode.ini"
    grep -q '^\[slam\]$' "$work/$mode.ini" || printf '[slam]\nline_updates = %s\n' "$mode" >> "$work/$mode.ini"
    for seed in $(seq "$first" "$last"); do
      rawlog="$cache/$scenario-$seed.rawlog"
      [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" \
        --seed "$seed" --out "$rawlog" >&2
      echo "wall_readings_table.sh: $scenario seed $seed, line_updates = $mode" >&2
      "$sonarslam" slam --rawlog "$rawlog" --config "$work/$mode.ini" --out "$work/$scenario-$seed-$mode" \
        > /dev/null || { echo "wall_readings_table.sh: $scenario seed $seed ($mode) failed" >&2; exit 1; }
    done
    files=("$work/$scenario"-*-"$mode"/metrics.json)
    ratio="$(jq -s '[.[] | .rpe_per_m.ekf / .rpe_per_m.odometry] | sort |
                   ((.[(length-1)/2|floor] + .[length/2|floor]) / 2 * 100 | round / 100)' "${files[@]}")"
    updates="$(jq -s '[.[] | .associations.line_updates] | sort |
                     ((.[(length-1)/2|floor] + .[length/2|floor]) / 2)' "${files[@]}")"
    walls="-"
    [[ $scenario == pioneer_office ]] &&
      walls="$(jq -s '[.[] | .walls.mapped] | sort | ((.[(length-1)/2|floor] + .[length/2|floor]) / 2)' "${files[@]}")
/ $(jq -s '[.[] | .walls.aligned.mapped] | sort | ((.[(length-1)/2|floor] + .[length/2|floor]) / 2)' "${files[@]}") of
$(jq -r '.walls.aligned.mapped + (.walls.aligned.unmapped | length)' "${files[0]}")"
    echo "| $scenario | $mode | $(median_worst .ate_rmse_m.ekf 10000 "${files[@]}") |" \
         "$(median_worst .nees.mean 100 "${files[@]}") | $ratio | $updates | ${walls//$'\n'/ } |" \
         "$(jq -s '[.[] | .range_scale_error.estimate] | sort | ((.[(length-1)/2|floor] + .[length/2|floor]) / 2 * 100000 | round / 100000)' "${files[@]}") |"
  done
done
