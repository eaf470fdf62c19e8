#!/usr/bin/env bash
# The docs/offline-optimum.md table for `[smoother] estimate_odometry_bias` (the smoother estimating the
# odometry's turn scale error and heading drift, the filter's two vehicle states): per scenario,
# `sonarslam slam` with the scenario's config, then `sonarslam smooth` on two copies of the
# folder, with the option off and on (the rest of the config as it is). Medians of the
# smoother's and the oracle's ATE. Markdown on stdout, progress on stderr.
#
#   tools/smoother_bias_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED]   (defaults: build, 1, 10)
#
# RAWLOG_CACHE=DIR keeps (and reuses) the simulated logs there.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
seeds_and_cache "${2:-}" "${3:-}"

# variant CONFIG VALUE OUT: CONFIG with [smoother] estimate_odometry_bias = VALUE.
variant() {
  awk -v value="$2" '
    /^\[/ { if (in_smoother && !done) { print "estimate_odometry_bias = " value; done = 1 }
            in_smoother = ($0 == "[smoother]") }
    in_smoother && /^estimate_odometry_bias *=/ { print "estimate_odometry_bias = " value; done = 1; next }
    { print }
    END { if (!done) { if (!in_smoother) print "[smoother]"; print "estimate_odometry_bias = " value } }' "$1" > "$3"
}

echo "| scenario (config) | seeds | EKF ATE [mm] | smoother ATE off -> on [mm] | worst | oracle ATE off -> on [mm] | smoother's turn scale error (median) |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for scenario in home_like poles office pioneer_corridor pioneer_office; do
  config="$(config_for "$scenario")"
  variant "$config" false "$work/off.ini"
  variant "$config" true "$work/on.ini"
  off=() on=()
  for seed in $(seq "$first" "$last"); do
    echo "$script_name: $scenario seed $seed" >&2
    rawlog="$cache/$scenario-$seed.rawlog"
    [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" \
      --seed "$seed" --out "$rawlog" > /dev/null
    dir="$work/$scenario-$seed"
    "$sonarslam" slam --rawlog "$rawlog" --config "$config" --out "$dir/ekf" > /dev/null
    for v in off on; do
      rm -rf "$dir/$v"
      cp -r "$dir/ekf" "$dir/$v"
      "$sonarslam" smooth --rawlog "$rawlog" --slam "$dir/$v" --config "$work/$v.ini" > /dev/null
    done
    off+=("$dir/off/metrics.json")
    on+=("$dir/on/metrics.json")
  done
  median() { median_worst "$1" 10000 "${@:2}" | cut -d' ' -f1; }
  mm() { median_worst "$1" 10 "${@:2}"; }
  printf "| %s (%s) | %s-%s | %s | %s -> %s | %s -> %s | %s -> %s | %s |\n" "$scenario" \
    "$(basename "$config" .ini)" "$first" "$last" \
    "$(mm '.ate_rmse_m.ekf * 1000' "${off[@]}" | cut -d' ' -f1)" \
    "$(mm '.ate_rmse_m.smoother * 1000' "${off[@]}" | cut -d' ' -f1)" \
    "$(mm '.ate_rmse_m.smoother * 1000' "${on[@]}" | cut -d' ' -f1)" \
    "$(mm '.ate_rmse_m.smoother * 1000' "${off[@]}" | cut -d' ' -f3)" \
    "$(mm '.ate_rmse_m.smoother * 1000' "${on[@]}" | cut -d' ' -f3)" \
    "$(mm '.ate_rmse_m.smoother_oracle * 1000' "${off[@]}" | cut -d' ' -f1)" \
    "$(mm '.ate_rmse_m.smoother_oracle * 1000' "${on[@]}" | cut -d' ' -f1)" \
    "$(median '.smoother.turn_scale_error' "${on[@]}")"
done
