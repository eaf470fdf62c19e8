#!/usr/bin/env bash
# Regenerates docs/feature-detection.md's detection table: the paper's ablation (one row per config) on the
# simulated `poles` and `home_like` scenarios, and
# the line detector with the centreline and the tangent fit (and the hybrid: centreline
# direction, tangent offset). Prints Markdown to stdout; progress goes to stderr. The Pioneer
# scenarios, which need their ring's timing, are in tools/real_rings_table.sh.
#
#   tools/detection_table.sh [BUILD_DIR]      (default: build)
#
# The runs are the committed simulated rawlogs datasets/<scenario>.rawlog (when one is missing
# the scenario is simulated with its own seed); every config runs through `sonarslam detect`,
# which scores against the scenario embedded in the rawlog.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"


# Configs equal to default.ini but with the line fit switched: default.ini is the only
# source of the values, so the line rows differ in the fit alone.
grep -q '^fit = tangent$' "$repo/config/default.ini" ||
  { echo "detection_table.sh: no 'fit = tangent' line in config/default.ini" >&2; exit 2; }
for fit in centerline hybrid; do
  sed "s/^fit = tangent\$/fit = $fit/" "$repo/config/default.ini" > "$work/$fit.ini"
done

fmt() { jq -r "$1 | if . == null then \"n/a\" else (. * 1000 | round / 1000 | tostring) end" "$2"; }

echo "| scenario | config | steps with a point feature / steps | precision | recall | RMSE [m] | on-wall fraction |"
echo "|---|---|---|---|---|---|---|"
for scenario in poles home_like; do
  rawlog="$repo/datasets/$scenario.rawlog"
  if [[ ! -f "$rawlog" ]]; then
    rawlog="$work/$scenario.rawlog"
    "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" --out "$rawlog" >&2
  fi
  for config in tbf_original tbf_stable tbf_stable_window default; do
    out="$work/$scenario-$config"
    "$sonarslam" detect --rawlog "$rawlog" --config "$repo/config/$config.ini" --out "$out" >&2
    j="$out/detection.json"
    echo "| $scenario | $config | $(jq -r '.point.steps_with_feature' "$j") / $(jq -r '.steps' "$j")" \
         "| $(fmt .point.precision "$j") | $(fmt .point.recall "$j") | $(fmt .point.rmse_m "$j")" \
         "| $(fmt .point.on_wall_fraction "$j") |"
  done
  for fit in centerline hybrid; do
    "$sonarslam" detect --rawlog "$rawlog" --config "$work/$fit.ini" --out "$work/$scenario-$fit" >&2
  done
done

echo
echo "| scenario | line fit | steps with a line / steps | lines | precision | angle RMSE [deg] | offset RMSE [m] | mean offset [m] | endpoint error [m] |"
echo "|---|---|---|---|---|---|---|---|---|"
for scenario in poles home_like; do
  for fit in centerline tangent hybrid; do
    if [[ $fit == tangent ]]; then j="$work/$scenario-default/detection.json"; else j="$work/$scenario-$fit/detection.json"; fi
    echo "| $scenario | $fit | $(jq -r '.line.steps_with_feature' "$j") / $(jq -r '.steps' "$j")" \
         "| $(jq -r '.line.count' "$j") | $(fmt .line.precision "$j") | $(fmt .line.angle_rmse_deg "$j")" \
         "| $(fmt .line.offset_rmse_m "$j") | $(fmt .line.offset_mean_m "$j") | $(fmt .line.endpoint_error_m "$j") |"
  done
done
