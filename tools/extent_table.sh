#!/usr/bin/env bash
# The docs/ekf-slam.md line-extents table (issue 12 item 6): each scenario's configuration (home_like
# and poles config/default.ini, pioneer_office and hall config/pioneer_p3dx.ini) against the
# same with the paper's segments ([line_detector] extent = beam_edges) and, for default.ini,
# the gap those segments were tuned with (line_extent_gap_m = 0.5). Medians over seeds of
# `sonarslam slam` (metrics.json: ATE, walls, walls.line_extents) and `sonarslam detect` (line
# precision). Markdown on stdout, progress on stderr.
#
#   tools/extent_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED]     (defaults: build, 11, 20)
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
first="${2:-11}"
last="${3:-20}"

# beam_edges CONFIG OUT: CONFIG with the paper's segments (and default.ini's former gap).
beam_edges() {
  awk -v gap="$3" '/^extent *=/ || (gap != "" && /^line_extent_gap_m *=/) { next } { print }
       /^\[line_detector\]$/ { print "extent = beam_edges" }
       gap != "" && /^\[slam\]$/ { print "line_extent_gap_m = " gap }' "$1" > "$2"
}
beam_edges "$repo/config/default.ini" "$work/default_beam.ini" 0.5
beam_edges "$repo/config/pioneer_p3dx.ini" "$work/pioneer_p3dx_beam.ini" ""
grep -q '^extent = beam_edges$' "$work/pioneer_p3dx_beam.ini" ||
  { echo "extent_table.sh: config/pioneer_p3dx.ini lost its [line_detector] section" >&2; exit 2; }

median() { jq -s "map($1) | sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end * $2 | round / $2"; }
echo "| scenario, seeds $first-$last, medians | segments | EKF ATE [m] | worst EKF ATE [m] | walls mapped (anchored) | line extents [m] | off the true faces [m] | faces mapped by 2+ lines | line landmarks | line precision |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for scenario in home_like poles pioneer_office hall; do
  # hall is driven by a Pioneer too (tools/hall_table.sh); config_for knows the pioneer_* only.
  config="$(config_for "$scenario")"
  [[ $scenario == hall ]] && config="$repo/config/pioneer_p3dx.ini"
  beam="$work/$(basename "$config" .ini)_beam.ini"
  for seed in $(seq "$first" "$last"); do
    "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" --seed "$seed" \
      --out "$work/$scenario-$seed.rawlog" >&2
  done
  for variant in beam feet; do
    c=$([[ $variant == beam ]] && echo "$beam" || echo "$config")
    m=() d=()
    for seed in $(seq "$first" "$last"); do
      out="$work/$scenario-$variant-$seed"
      "$sonarslam" slam --rawlog "$work/$scenario-$seed.rawlog" --config "$c" --out "$out" > /dev/null ||
        { echo "extent_table.sh: $scenario seed $seed ($variant) failed" >&2; exit 1; }
      "$sonarslam" detect --rawlog "$work/$scenario-$seed.rawlog" --config "$c" --out "$out-detect" > /dev/null
      m+=("$out/metrics.json") d+=("$out-detect/detection.json")
    done
    label=$([[ $variant == beam ]] && echo "middle beam's edges (before)" || echo "transducers' feet")
    s() { cat "${m[@]}" | median "$1" "$2"; }
    echo "| $scenario | $label | $(s .ate_rmse_m.ekf 10000) | $(cat "${m[@]}" | jq -s 'map(.ate_rmse_m.ekf) | max * 10000 | round / 10000')" \
         "| $(s .walls.mapped 10) of $(s .walls.stretches 10) | $(s .walls.line_extents.extent_m 100)" \
         "| $(s .walls.line_extents.off_faces_m 100) (aligned $(s .walls.line_extents.aligned.off_faces_m 100))" \
         "| $(s .walls.line_extents.faces_mapped_several_times 10) | $(s .landmarks.lines 10)" \
         "| $(cat "${d[@]}" | median .line.precision 1000) |"
  done
done
