#!/usr/bin/env bash
# The docs/ekf-slam.md table for the observability-constrained EKF on the Pioneer: config/pioneer_p3dx.ini
# as committed (since session 18 with the four lines of the observability-constrained EKF:
# [slam] jacobians = observability_constrained, max_pairing_sigma_m = 0.2,
# local_match_min_pairings = 2, [line_detector] reject_unresolved_normal = true) against its
# variant at the current estimate, the file before session 18 (jacobians = current,
# max_pairing_sigma_m = 0, local_match_min_pairings = 1, reject_unresolved_normal = false).
# `sonarslam slam` per seed; medians (and worst) of the EKF's ATE, of the per-seed ratio to the
# odometry's ATE and of the robot-pose NEES mean, the seeds whose 20 corridor wall stretches are
# all mapped by readings (pioneer_office), the Monte-Carlo NEES, the EKF's and the output pose's
# RPE per metre against the odometry's (medians of the per-seed ratios) and the output pose's
# resets (summed). Markdown on stdout, progress on stderr.
#
#   tools/observability_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED] [SCENARIO]
#   (defaults: build, 1, 10, pioneer_office)
#
# RAWLOG_CACHE=DIR keeps (and reuses) the simulated logs there (as SCENARIO-SEED.rawlog).
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
seeds_and_cache "${2:-}" "${3:-}"
scenario="${4:-pioneer_office}"

p3dx="$repo/config/pioneer_p3dx.ini"
current="$work/current.ini"
sed -e 's/^jacobians = observability_constrained$/jacobians = current/' \
    -e 's/^max_pairing_sigma_m = 0.2$/max_pairing_sigma_m = 0/' \
    -e 's/^local_match_min_pairings = 2$/local_match_min_pairings = 1/' \
    -e 's/^reject_unresolved_normal = true$/reject_unresolved_normal = false/' "$p3dx" > "$current"
for line in 'jacobians = current' 'max_pairing_sigma_m = 0' \
            'local_match_min_pairings = 1' 'reject_unresolved_normal = false'; do
  grep -qx "$line" "$current" ||
    { echo "$script_name: config/pioneer_p3dx.ini no longer has the line the variant changes into '$line'" >&2; exit 2; }
done

echo "| $scenario, seeds $first-$last | EKF ATE [m] median / worst | EKF / odometry ATE, median | robot NEES mean, median / worst | seeds with every stretch by readings | Monte-Carlo NEES mean (95 % band), share of steps inside | RPE / odometry's: EKF, output pose (resets) |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for config in "$p3dx" "$current"; do
  label=$([[ $config == "$p3dx" ]] && echo "config/pioneer_p3dx.ini (observability-constrained)" || echo "at the current estimate (the file before session 18)")
  metrics=() nees=()
  for seed in $(seq "$first" "$last"); do
    echo "$script_name: $(basename "$config" .ini) seed $seed" >&2
    rawlog="$cache/$scenario-$seed.rawlog"
    [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" \
      --seed "$seed" --out "$rawlog" > /dev/null
    dir="$work/$(basename "$config" .ini)-$seed"
    "$sonarslam" slam --rawlog "$rawlog" --config "$config" --out "$dir" > /dev/null
    metrics+=("$dir/metrics.json")
    nees+=("$dir/nees.csv")
  done
  full=$(jq -s '[.[] | select(.walls.by_readings != null and (.walls.by_readings.unmapped | length) == 0)] | length' "${metrics[@]}")
  walls=$(jq -s '[.[] | select(.walls.by_readings != null)] | length' "${metrics[@]}")
  mc=$(monte_carlo_nees x "${nees[@]}" | sed -n 's/.*mean \([0-9.]*\), inside its 95% interval \(\[[^]]*\]\) on \([0-9.]*\) of the steps/\1 \2, \3/p')
  resets=$(jq -s '[.[] | .output_pose.resets] | add' "${metrics[@]}")
  printf "| %s | %s | %s | %s | %s | %s | %s, %s (%s) |\n" "$label" \
    "$(median_worst '.ate_rmse_m.ekf' 1000 "${metrics[@]}")" \
    "$(median_worst '.ate_rmse_m.ekf / .ate_rmse_m.odometry' 100 "${metrics[@]}" | cut -d' ' -f1)" \
    "$(median_worst '.nees.mean' 10 "${metrics[@]}")" \
    "$([[ $walls -gt 0 ]] && echo "$full of $walls" || echo -)" "$mc" \
    "$(median_worst '.rpe_per_m.ekf / .rpe_per_m.odometry' 100 "${metrics[@]}" | cut -d' ' -f1)" \
    "$(median_worst '.rpe_per_m.output / .rpe_per_m.odometry' 100 "${metrics[@]}" | cut -d' ' -f1)" "$resets"
done
