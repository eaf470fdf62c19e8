#!/usr/bin/env bash
# Regenerates docs/real-rings.md's real-rings tables (issue 8): the simulated Pioneer logs, whose rings
# fire one transducer after another and whose drivers repeat old values, through `sonarslam
# run` with config/pioneer_p3dx.ini, with the repeats dropped (the default) and kept; the same
# pioneer_office run simulated without repeats (`[ring_timing] publish = fresh`: the same pings,
# each published once, as a driver that sends one message per ping); pioneer_office with every
# sonar pinging at every publish (simultaneous firing, 3x the pings: another run); and the real
# Udacity RoboND log when ../shared/datasets/real/ has it. Markdown on stdout, progress on
# stderr.
#
#   tools/real_rings_table.sh [BUILD_DIR]      (default: build)
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"

p3dx="$repo/config/pioneer_p3dx.ini"
sed 's/^repeated_readings = drop$/repeated_readings = keep/' "$p3dx" > "$work/keep.ini"
sed 's/^firing = sequential$/firing = simultaneous/' "$p3dx" > "$work/simultaneous.ini"
# config/pioneer_p3dx.ini before session 12: no wall openings (readings past a seen door
# recess update the wall).
sed -e 's/^wall_opening_depth_m = 0.06$/wall_opening_depth_m = 0/' "$p3dx" > "$work/noopenings.ini"
grep -q '^repeated_readings = keep$' "$work/keep.ini" && grep -q '^firing = simultaneous$' "$work/simultaneous.ini" &&
  grep -q '^wall_opening_depth_m = 0$' "$work/noopenings.ini" ||
  { echo "real_rings_table.sh: config/pioneer_p3dx.ini lost its [input], [ring_timing] or [slam] line" >&2; exit 2; }
# pioneer_office without repeats: the same pings, each published once (the same run: the
# sequential schedule and the same noise draws).
sed 's/^firing = sequential$/firing = sequential\npublish = fresh/' \
  "$repo/datasets/scenarios/pioneer_office.ini" > "$work/pioneer_office_fresh.ini"
# pioneer_office with every sonar pinging at every publish (simultaneous firing, 3x the pings).
sed 's/^firing = sequential$/firing = simultaneous/' "$repo/datasets/scenarios/pioneer_office.ini" \
  > "$work/pioneer_office_every_sonar.ini"
grep -q '^publish = fresh$' "$work/pioneer_office_fresh.ini" &&
  grep -q '^firing = simultaneous$' "$work/pioneer_office_every_sonar.ini" ||
  { echo "real_rings_table.sh: datasets/scenarios/pioneer_office.ini lost its 'firing = sequential'" >&2; exit 2; }
"$sonarslam" simulate --scenario "$work/pioneer_office_fresh.ini" --out "$work/fresh.rawlog" >&2
"$sonarslam" simulate --scenario "$work/pioneer_office_every_sonar.ini" --out "$work/every_sonar.rawlog" >&2

r() { jq -r "$1 | if . == null then \"n/a\" else (. * ${3:-1000} | round / ${3:-1000} | tostring) end" "$2"; }

# run NAME RAWLOG CONFIG: detect and the whole job into $work/NAME.
run() {
  "$sonarslam" detect --rawlog "$2" --config "$3" --out "$work/$1-detect" >&2
  "$sonarslam" run "$2" --config "$3" --baseline --out "$work/$1" > "$work/$1.log" 2>&1 ||
    { cat "$work/$1.log" >&2; exit 1; }
}
run corridor "$repo/datasets/pioneer_corridor.rawlog" "$p3dx"
run office "$repo/datasets/pioneer_office.rawlog" "$p3dx"
run office_keep "$repo/datasets/pioneer_office.rawlog" "$work/keep.ini"
run office_default "$repo/datasets/pioneer_office.rawlog" "$repo/config/default.ini"
run office_fresh "$work/fresh.rawlog" "$p3dx"
run office_every_sonar "$work/every_sonar.rawlog" "$work/simultaneous.ini"

echo "| log | config | fresh readings | steps with a point / steps | point precision | recall | on-wall | lines (motion) | line precision | EKF ATE [m] | odometry ATE [m] | stock ATE [m] | oracle ATE [m] | map points / lines |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
row() {
  local d="$work/$1-detect/detection.json" m="$work/$1/metrics.json"
  echo "| $2 | $3 | $(r .readings.fresh_fraction "$d") | $(jq -r .point.steps_with_feature "$d") / $(jq -r .steps "$d")" \
       "| $(r .point.precision "$d") | $(r .point.recall "$d") | $(r .point.on_wall_fraction "$d")" \
       "| $(jq -r .line.count "$d") ($(jq -r .line.motion_count "$d")) | $(r .line.precision "$d")" \
       "| $(r .ate_rmse_m.ekf "$m") | $(r .ate_rmse_m.odometry "$m") | $(r .ate_rmse_m.mrpt_stock "$m")" \
       "| $(r .ate_rmse_m.smoother_oracle "$m") | $(jq -r .landmarks.points "$m") / $(jq -r .landmarks.lines "$m") |"
}
row corridor pioneer_corridor "pioneer_p3dx"
row office pioneer_office "pioneer_p3dx"
row office_keep pioneer_office "pioneer_p3dx, repeats kept"
row office_default pioneer_office "default (timing and repeats ignored)"
row office_fresh "pioneer_office, no repeats (each ping published once)" "pioneer_p3dx"
row office_every_sonar "pioneer_office, every sonar at every publish (3x the pings)" "pioneer_p3dx, simultaneous"

udacity="$repo/../shared/datasets/real/udacity-robond-8sonar"
if [[ -f "$udacity/measurement.txt" ]]; then
  "$sonarslam" import-text --ranges "$udacity/measurement.txt" --poses "$udacity/poses.txt" \
    --format "$repo/config/udacity_robond_8sonar.ini" --out "$work/udacity.rawlog" >&2
  # The log's own file (units, geometry, and the run settings of a sparse 8-sonar ring).
  { cat "$repo/config/udacity_robond_8sonar.ini"; printf '\n[input]\nrepeated_readings = keep\n'; } \
    > "$work/udacity_keep.ini"
  echo
  echo "| real Udacity log (config/udacity_robond_8sonar.ini) | fresh readings | steps with a point | points | lines (motion) | map points / lines |"
  echo "|---|---|---|---|---|---|"
  # The last row: no --config at all, as a new user runs it (the auto settings).
  for config in "$repo/config/udacity_robond_8sonar.ini" "$work/udacity_keep.ini" none; do
    name=$(basename "$config" .ini)
    args=(); [[ $config == none ]] || args=(--config "$config")
    "$sonarslam" detect --rawlog "$work/udacity.rawlog" "${args[@]}" --out "$work/u-$name-detect" >&2
    "$sonarslam" slam --rawlog "$work/udacity.rawlog" "${args[@]}" --out "$work/u-$name" >&2
    d="$work/u-$name-detect/detection.json" m="$work/u-$name/metrics.json"
    case $name in
      udacity_keep) label="repeats kept" ;;
      none) label="no --config (auto: window $(jq -r .resolved.tbf.window_size "$m") slots, $(jq -r .resolved.slam.confirmations "$m") confirmations, theta_t 20)" ;;
      *) label="repeats dropped (default)" ;;
    esac
    echo "| $label | $(r .readings.fresh_fraction "$d") | $(jq -r .point.steps_with_feature "$d") / $(jq -r .steps "$d")" \
         "| $(jq -r .point.count "$d") | $(jq -r .line.count "$d") ($(jq -r .line.motion_count "$d"))" \
         "| $(jq -r .landmarks.points "$m") / $(jq -r .landmarks.lines "$m") |"
  done
fi

# One seed says little on pioneer_office: the EKF's association decides much of the result, and
# seed 11 (the committed log) happened to suit the configuration before the tuning below. The
# medians over twenty seeds of the same scenario: seeds 1-10 were used to choose the settings of
# config/pioneer_p3dx.ini, seeds 11-20 were not (the figures to trust).
median() { jq -s "map($1) | sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end"; }
seeds_row() {  # seeds_row LABEL CONFIG RAWLOG_PREFIX FIRST LAST
  local label=$1 config=$2 prefix=$3 folders=()
  for seed in $(seq "$4" "$5"); do
    "$sonarslam" run "$work/$prefix$seed.rawlog" --config "$config" --baseline \
      --out "$work/seeds-$prefix-$(basename "$config" .ini)-$seed" > /dev/null 2>&1 ||
      { echo "real_rings_table.sh: $label seed $seed failed" >&2; exit 1; }
    folders+=("$work/seeds-$prefix-$(basename "$config" .ini)-$seed/metrics.json")
  done
  m() { cat "${folders[@]}" | median "$1" | jq -r ". * 1000 | round / 1000"; }
  local worst all
  worst=$(cat "${folders[@]}" | jq -s 'map(.ate_rmse_m.ekf / .ate_rmse_m.odometry) | max * 100 | round / 100')
  # Seeds on which every stretch is one line landmark by its own readings (walls.by_readings).
  all=$(cat "${folders[@]}" | jq -s 'map(select(.walls.by_readings.mapped == .walls.stretches)) | length')
  echo "| $label | $4-$5 | $(m .ate_rmse_m.odometry) | $(m .ate_rmse_m.ekf) | $(m .ate_rmse_m.mrpt_stock)" \
       "| $(m .ate_rmse_m.smoother) | $(m .ate_rmse_m.smoother_oracle)" \
       "| $(m '.ate_rmse_m.ekf / .ate_rmse_m.odometry') | $worst | $(m .walls.mapped) / $(m .walls.aligned.mapped) of 20" \
       "| $(m .walls.by_readings.mapped) of 20; all 20 on $all of $(( $5 - $4 + 1 )) |"
}
for seed in $(seq 1 60); do
  "$sonarslam" simulate --scenario "$repo/datasets/scenarios/pioneer_office.ini" --seed "$seed" \
    --out "$work/office$seed.rawlog" >&2
  [[ $seed -gt 20 ]] && continue
  "$sonarslam" simulate --scenario "$work/pioneer_office_fresh.ini" --seed "$seed" \
    --out "$work/fresh$seed.rawlog" >&2
  [[ $seed -le 10 ]] && continue
  "$sonarslam" simulate --scenario "$work/pioneer_office_every_sonar.ini" --seed "$seed" \
    --out "$work/everysonar$seed.rawlog" >&2
done
echo
echo "| pioneer_office, medians over seeds | seeds | odometry ATE [m] | EKF ATE [m] | stock ATE [m] | smoother ATE [m] | oracle ATE [m] | EKF / odometry | worst EKF / odometry | walls mapped (anchored / aligned) | walls mapped by their readings |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
seeds_row "pioneer_p3dx (tuning seeds)" "$p3dx" office 1 10
seeds_row "pioneer_p3dx" "$p3dx" office 11 20
seeds_row "pioneer_p3dx, repeats kept" "$work/keep.ini" office 11 20
seeds_row "no repeats (each ping published once; tuning seeds)" "$p3dx" fresh 1 10
seeds_row "no repeats (each ping published once)" "$p3dx" fresh 11 20
seeds_row "every sonar at every publish (3x the pings), pioneer_p3dx simultaneous" "$work/simultaneous.ini" everysonar 11 20
# Seeds 21-60 were simulated in session 9 to compare the two ways of updating walls (41-60
# looked at only after 1-40), since ten seeds of this log decide little. The last rows turn
# the wall openings off, as before session 12.
seeds_row "pioneer_p3dx (further seeds)" "$p3dx" office 21 60
seeds_row "before session 12: no wall openings (tuning seeds)" "$work/noopenings.ini" office 1 10
seeds_row "before session 12: no wall openings" "$work/noopenings.ini" office 11 20
seeds_row "before session 12: no wall openings (further seeds)" "$work/noopenings.ini" office 21 60
