#!/usr/bin/env bash
# The large-space table (issue 12 item 7): datasets/scenarios/hall.ini over noise seeds, through
# `sonarslam run --config config/pioneer_p3dx.ini`, with the local-map match and the duplicate
# merge (the defaults) and without them (local_match = false, merge_duplicates = false).
# Medians over seeds; Markdown on stdout, progress on stderr.
#
#   tools/hall_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED]     (defaults: build, 11, 20)
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
first="${2:-11}"
last="${3:-20}"
p3dx="$repo/config/pioneer_p3dx.ini"
sed 's/^merge_duplicates = true$/merge_duplicates = false\nlocal_match = false/' "$p3dx" > "$work/off.ini"
grep -q '^local_match = false$' "$work/off.ini" ||
  { echo "hall_table.sh: config/pioneer_p3dx.ini lost its [slam] merge_duplicates = true line" >&2; exit 2; }

for seed in $(seq "$first" "$last"); do
  "$sonarslam" simulate --scenario "$repo/datasets/scenarios/hall.ini" --seed "$seed" \
    --out "$work/hall$seed.rawlog" >&2
done
median() { jq -s "map($1) | sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end * 1000 | round / 1000"; }
echo "| hall, seeds $first-$last, medians | odometry ATE [m] | EKF ATE [m] | smoother ATE [m] | oracle ATE [m] | EKF / odometry | EKF / oracle | worst EKF / odometry | duplicated landmarks |"
echo "|---|---|---|---|---|---|---|---|---|"
for config in "$p3dx" "$work/off.ini"; do
  label=$([[ $config == "$p3dx" ]] && echo "pioneer_p3dx (local match, merge)" || echo "local match and merge off")
  files=()
  for seed in $(seq "$first" "$last"); do
    out="$work/$(basename "$config" .ini)-$seed"
    "$sonarslam" run "$work/hall$seed.rawlog" --config "$config" --out "$out" > "$out.log" 2>&1 ||
      { cat "$out.log" >&2; exit 1; }
    files+=("$out/metrics.json")
  done
  m() { cat "${files[@]}" | median "$1"; }
  worst=$(cat "${files[@]}" | jq -s 'map(.ate_rmse_m.ekf / .ate_rmse_m.odometry) | max * 100 | round / 100')
  echo "| $label | $(m .ate_rmse_m.odometry) | $(m .ate_rmse_m.ekf) | $(m .ate_rmse_m.smoother)" \
       "| $(m .ate_rmse_m.smoother_oracle) | $(m '.ate_rmse_m.ekf / .ate_rmse_m.odometry')" \
       "| $(m '.ate_rmse_m.ekf / .ate_rmse_m.smoother_oracle') | $worst | $(m .smoother_oracle.duplicated_landmarks) |"
done
