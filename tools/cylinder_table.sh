#!/usr/bin/env bash
# The docs/ekf-slam.md cylinder-landmarks table (issue 12 item 2): [slam] point_model = cylinder (the
# default) against point (the paper's points; the smoother's radii then held at 0,
# [smoother] radius_prior_std_m = 0). For the column scenario (a 0.2 m column at (3, 2.5)
# driven round twice): point landmarks within 0.4 m of the column's centre in map.json (goal
# 1) and the radius of the nearest (goal 0.2 within 3 cm), EKF and smoother. For home_like,
# poles (config/default.ini): EKF and smoother ATE over the seeds; pioneer_office
# and hall (config/pioneer_p3dx.ini, both models set explicitly) on seed 11 only (their runs
# are long). Medians and worst over the
# seeds. Markdown on stdout, progress on stderr.
#
#   tools/cylinder_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED]     (defaults: build, 1, 10)
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
first="${2:-1}"
last="${3:-10}"

# with_model MODEL PRIOR CONFIG OUT: CONFIG with [slam] point_model = MODEL and [smoother]
# radius_prior_std_m = PRIOR (0 holds the smoother's radii at the map's).
with_model() {
  awk -v model="$1" -v prior="$2" '/^point_model *=/ || /^radius_prior_std_m *=/ { next } { print }
       /^\[slam\]$/ { print "point_model = " model }
       /^\[smoother\]$/ { print "radius_prior_std_m = " prior; smoother = 1 }
       END { if (!smoother) print "[smoother]\nradius_prior_std_m = " prior }' "$3" > "$4"
}
# The Pioneer configuration keeps points as points (its comments say why): both variants are
# set explicitly, so the table compares the models on every scenario.
for config in default pioneer_p3dx; do
  with_model point 0 "$repo/config/$config.ini" "$work/${config}_point.ini"
  with_model cylinder 0.1 "$repo/config/$config.ini" "$work/${config}_cylinder.ini"
  grep -q '^point_model = cylinder$' "$work/${config}_cylinder.ini" ||
    { echo "cylinder_table.sh: config/$config.ini lost its [slam] section" >&2; exit 2; }
done

stat() { jq -s "map($1) | sort | (if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end * $2 | round / $2 | tostring) + \" / \" + (${3:-max} * $2 | round / $2 | tostring)"; }
# near MAP: {count, radius of the nearest} of the point landmarks within 0.4 m of (3, 2.5).
near() {
  jq '[.landmarks[] | select(.type == "point") | {d: (((.params[0] - 3.0) | . * .) + ((.params[1] - 2.5) | . * .) | sqrt), r: (.radius // 0)} | select(.d < 0.4)]
      | {count: length, radius: (if length == 0 then null else (sort_by(.d) | .[0].r) end)}' "$1"
}

echo "| scenario (seeds $first-$last; pioneer_office, hall 11) | point_model | odometry ATE [mm] median | EKF ATE [mm] median / worst | smoother ATE [mm] median / worst | column: landmarks within 0.4 m, median / worst | column radius EKF [m], median / worst error | column radius smoother [m], median / worst error |"
echo "|---|---|---|---|---|---|---|---|"
for scenario in column home_like poles pioneer_office hall; do
  config="$(config_for "$scenario")"
  seeds="$(seq "$first" "$last")"
  [[ $scenario == pioneer_office || $scenario == hall ]] && seeds=11
  for seed in $seeds; do
    "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" --seed "$seed" \
      --out "$work/$scenario-$seed.rawlog" >&2
  done
  for variant in cylinder point; do
    c="$work/$(basename "$config" .ini)_$variant.ini"
    m=() e=() s=()
    for seed in $seeds; do
      out="$work/$scenario-$variant-$seed"
      "$sonarslam" run "$work/$scenario-$seed.rawlog" --config "$c" --out "$out" > /dev/null ||
        { echo "cylinder_table.sh: $scenario seed $seed ($variant) failed" >&2; exit 1; }
      m+=("$out/metrics.json")
      if [[ $scenario == column ]]; then
        near "$out/map.json" > "$out/near_ekf.json" && e+=("$out/near_ekf.json")
        near "$out/smoothed_map.json" > "$out/near_smoother.json" && s+=("$out/near_smoother.json")
      fi
    done
    row="| $scenario | $variant | $(cat "${m[@]}" | stat '.ate_rmse_m.odometry' 10000 | jq -r 'split(" / ") | .[0] | tonumber * 1000 | . * 10 | round / 10')"
    row+=" | $(cat "${m[@]}" | stat '.ate_rmse_m.ekf' 10000 | jq -r 'split(" / ") | map(tonumber * 1000 | . * 10 | round / 10 | tostring) | join(" / ")')"
    row+=" | $(cat "${m[@]}" | stat '.ate_rmse_m.smoother' 10000 | jq -r 'split(" / ") | map(tonumber * 1000 | . * 10 | round / 10 | tostring) | join(" / ")')"
    if [[ $scenario == column ]]; then
      row+=" | $(cat "${e[@]}" | stat '.count' 1 | jq -r .)"
      row+=" | $(cat "${e[@]}" | stat '.radius // 0' 1000 'map(. - 0.2 | fabs) | max' | jq -r .)"
      row+=" | $(cat "${s[@]}" | stat '.radius // 0' 1000 'map(. - 0.2 | fabs) | max' | jq -r .) |"
    else
      row+=" | | | |"
    fi
    echo "$row"
  done
done
