#!/usr/bin/env bash
# Regenerates docs/offline-optimum.md's online-against-offline table (issue 5): `sonarslam run` on every
# committed scenario, then the EKF against the Ceres smoother (with the EKF's associations and,
# as the oracle, with the true ones). Prints Markdown to stdout; progress goes to stderr.
#
#   tools/comparison_table.sh [BUILD_DIR]      (default: build)
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"

# jq filters: millimetres and degrees of the final pose error, ATE in mm.
fpe() { jq -r "[.final_pose_error.$1 | .x_mm, .y_mm, .theta_deg] | map(. * 10 | round / 10) | \"\(.[0]) / \(.[1]) / \(.[2])\"" "$2"; }
ate() { jq -r ".ate_rmse_m.$1 * 10000 | round / 10" "$2"; }

echo "| scenario | ATE odometry [mm] | ATE EKF [mm] | ATE smoother [mm] | ATE oracle [mm] | EKF / smoother | final error EKF [mm/mm/deg] | final error smoother | smoother cost initial -> final (iterations) | smoother time [s] |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for scenario in home_like poles pioneer_corridor pioneer_office; do
  out="$work/$scenario"
  "$sonarslam" run "$repo/datasets/$scenario.rawlog" --config "$(config_for "$scenario")" --out "$out" > "$work/$scenario.log" 2>&1 ||
    { cat "$work/$scenario.log" >&2; exit 1; }
  m="$out/metrics.json"
  ratio=$(jq -r '(.ate_rmse_m.ekf / .ate_rmse_m.smoother) * 100 | round / 100' "$m")
  cost=$(jq -r '.smoother | "\(.initial_cost | round) -> \(.final_cost | round) (\(.iterations))"' "$m")
  seconds=$(jq -r '.smoother.seconds * 100 | round / 100' "$m")
  echo "| $scenario | $(ate odometry "$m") | $(ate ekf "$m") | $(ate smoother "$m") | $(ate smoother_oracle "$m") | $ratio | $(fpe ekf "$m") | $(fpe smoother "$m") | $cost | $seconds |"
done
