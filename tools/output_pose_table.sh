#!/usr/bin/env bash
# The docs/ekf-slam.md output-pose table (issue 12 item 5): the navigation output pose ([output_pose],
# output.tum) against the EKF's pose and the odometry on every committed scenario, in its
# configuration (home_like and poles config/default.ini, the Pioneer scenarios and hall
# config/pioneer_p3dx.ini). Medians over seeds of `sonarslam slam`: RPE per metre (1 m
# segments) of the odometry, the EKF and the output, ATE of the EKF and the output, the
# output's resets (the sum over the seeds). Markdown on stdout, progress on stderr. SETTINGS
# ("key=value ...", keys of [output_pose]) replace those keys in both configurations.
#
#   tools/output_pose_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED] [SETTINGS]
#   (defaults: build, 11, 20, none: the configurations as committed)
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
first="${2:-11}"
last="${3:-20}"
settings="${4:-}"

# with_settings CONFIG OUT: CONFIG with the [output_pose] keys of SETTINGS replaced (the section
# added at the end when CONFIG has none).
with_settings() {
  awk -v settings="$settings" '
    BEGIN { n = split(settings, kv, " "); for (i = 1; i <= n; i++) { split(kv[i], p, "="); key[p[1]] = p[2] } }
    function emit() { for (k in key) print k " = " key[k]; done = 1 }
    { for (k in key) if ($0 ~ "^" k " *=") next }
    { print }
    /^\[output_pose\]$/ { emit() }
    END { if (!done && n > 0) { print "[output_pose]"; emit() } }' "$1" > "$2"
}
with_settings "$repo/config/default.ini" "$work/default.ini"
with_settings "$repo/config/pioneer_p3dx.ini" "$work/pioneer_p3dx.ini"

median() { jq -s "map($1) | sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end * $2 | round / $2"; }
echo "| scenario, seeds $first-$last, medians${settings:+, $settings} | odometry RPE [m/m] | EKF RPE [m/m] | output RPE [m/m] | output / odometry RPE | EKF ATE [m] | output ATE [m] | output / EKF ATE | output resets (all seeds) |"
echo "|---|---|---|---|---|---|---|---|---|"
for scenario in home_like poles pioneer_corridor pioneer_office hall; do
  # hall is driven by a Pioneer too (tools/hall_table.sh); config_for knows the pioneer_* only.
  config="$work/$(basename "$(config_for "$scenario")")"
  [[ $scenario == hall ]] && config="$work/pioneer_p3dx.ini"
  m=()
  for seed in $(seq "$first" "$last"); do
    "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" --seed "$seed" \
      --out "$work/$scenario-$seed.rawlog" >&2
    out="$work/$scenario-$seed"
    "$sonarslam" slam --rawlog "$work/$scenario-$seed.rawlog" --config "$config" --out "$out" > /dev/null ||
      { echo "output_pose_table.sh: $scenario seed $seed failed" >&2; exit 1; }
    m+=("$out/metrics.json")
  done
  s() { cat "${m[@]}" | median "$1" "$2"; }
  resets=$(cat "${m[@]}" | jq -s 'map(.output_pose.resets) | add')
  echo "| $scenario | $(s .rpe_per_m.odometry 10000) | $(s .rpe_per_m.ekf 10000) | $(s .rpe_per_m.output 10000)" \
       "| $(s '.rpe_per_m.output / .rpe_per_m.odometry' 100) | $(s .ate_rmse_m.ekf 10000) | $(s .ate_rmse_m.output 10000)" \
       "| $(s '.ate_rmse_m.output / .ate_rmse_m.ekf' 100) | $resets |"
done
