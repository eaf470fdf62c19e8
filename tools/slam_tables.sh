#!/usr/bin/env bash
# Regenerates docs/ekf-slam.md's SLAM tables as Markdown on stdout (progress on stderr):
#   Table I on home_like (default seed) beside the paper's, with ATE, RPE and MRPT's stock
#   EKF-SLAM peer; a Monte Carlo over SEEDS noise seeds of home_like with the issue's goals;
#   the lines-off and points-off ablations over the same seeds; pioneer_corridor.
#
#   tools/slam_tables.sh [BUILD_DIR] [SEEDS] [FIRST_SEED]      (defaults: build, 10, 1)
#
# The Monte Carlo runs seeds FIRST_SEED .. FIRST_SEED + SEEDS - 1 (e.g. `11` after `10` for a
# held-out check of settings tuned on seeds 1-10).
# Every run is `sonarslam simulate --seed N` then `sonarslam slam --config config/default.ini`;
# the ablations change only use_lines / use_points in a copy of default.ini.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
seeds="${2:-10}"
first_seed="${3:-1}"
last_seed=$((first_seed + seeds - 1))
(( seeds >= 1 )) || { echo "slam_tables.sh: SEEDS must be at least 1" >&2; exit 2; }
(( first_seed >= 1 )) || { echo "slam_tables.sh: FIRST_SEED must be at least 1" >&2; exit 2; }

default_ini="$repo/config/default.ini"
sed 's/^use_lines = true$/use_lines = false/' "$default_ini" > "$work/lines_off.ini"
sed 's/^use_points = true$/use_points = false/' "$default_ini" > "$work/points_off.ini"
grep -q '^use_lines = false$' "$work/lines_off.ini" && grep -q '^use_points = false$' "$work/points_off.ini" ||
  { echo "slam_tables.sh: config/default.ini lacks use_lines / use_points = true" >&2; exit 2; }

# run SCENARIO SEED NAME CONFIG [--baseline mrpt]: simulate (once per scenario and seed), run slam.
run() {
  local scenario=$1 seed=$2 name=$3 config=$4; shift 4
  local rawlog="$work/$scenario-$seed.rawlog"
  [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" \
                          --seed "$seed" --out "$rawlog" >&2
  "$sonarslam" slam --rawlog "$rawlog" --config "$config" --out "$work/$scenario-$seed-$name" "$@" >&2
}
m() { echo "$work/$1-$2-$3/metrics.json"; }                     # metrics file of a run
r() { jq -r "$1 | if . == null then \"n/a\" else (. * ${3:-10} | round / ${3:-10} | tostring) end" "$2"; }

scenario_seed() { grep -m1 '^seed *=' "$repo/datasets/scenarios/$1.ini" | sed 's/.*= *//'; }

# ---- Table I -------------------------------------------------------------------------------
home_seed="$(scenario_seed home_like)"
run home_like "$home_seed" default "$default_ini" --baseline mrpt
j="$(m home_like "$home_seed" default)"
row() {  # label estimator
  echo "| $1 | $(r ".final_pose_error.$2.x_mm" "$j") | $(r ".final_pose_error.$2.y_mm" "$j")" \
       "| $(r ".final_pose_error.$2.theta_deg" "$j" 100) | $(r ".ate_rmse_m.$2" "$j" 1000)" \
       "| $(r ".rpe_per_m.$2" "$j" 1000) |"
}
echo "**Table I, home_like (seed $home_seed, $(jq -r .steps "$j") steps, five laps, 50 m)**: final pose error, ATE and RPE"
echo
echo "| estimate | x_err [mm] | y_err [mm] | theta_err [deg] | ATE RMSE [m] | RPE [m/m] |"
echo "|---|---|---|---|---|---|"
echo "| paper: odometry | 218.7 | 283.4 | 9.6 | | |"
echo "| paper: EKF-SLAM (points + lines) | 29.6 | 21.5 | 0.5 | | |"
row "odometry" odometry
row "sonarslam EKF (points + lines, JCBB)" ekf
row "MRPT stock CRangeBearingKFSLAM2D (points, its JCBB)" mrpt_stock
echo
echo "Innovations inside 2 sigma: features $(r .innovation.within_2sigma "$j" 10000), each alone points" \
     "$(r .innovation.within_2sigma_alone.points "$j" 10000), lines $(r .innovation.within_2sigma_alone.lines "$j" 10000); robot pose NEES mean" \
     "$(r .nees.mean "$j" 100) (3 dof; per-step 95% interval [0.216, 9.348], steps inside:" \
     "$(r .nees.fraction_inside_step_bounds "$j" 1000)); map: $(jq -r .landmarks.points "$j") points," \
     "$(jq -r .landmarks.lines "$j") lines (stock: $(jq -r .landmarks.mrpt_stock_points "$j") points);" \
     "filter $(r .timing.ms_per_step "$j" 1000) ms/step, stock $(r .timing.mrpt_stock_ms_per_step "$j" 1000) ms/step."

# ---- Monte Carlo and ablations ---------------------------------------------------------------
for seed in $(seq "$first_seed" "$last_seed"); do
  run home_like "$seed" default "$default_ini" --baseline mrpt
  run home_like "$seed" lines_off "$work/lines_off.ini"
  run home_like "$seed" points_off "$work/points_off.ini"
done
all() { for seed in $(seq "$first_seed" "$last_seed"); do m home_like "$seed" "$1"; done; }
# stat NAME JQ_EXPR: median and worst (max) over seeds of a per-run number.
stat() {
  jq -s "[.[] | $2] | sort | {median: (if length % 2 == 1 then .[length/2|floor] else (.[length/2-1] + .[length/2]) / 2 end), worst: max}" $(all "$1")
}
fmtstat() { jq -r "\"\(.median * $2 | round / $2) / \(.worst * $2 | round / $2)\"" <<<"$1"; }
mc_row() {  # label name estimator
  local x y t a
  x="$(stat "$2" ".final_pose_error.$3.x_mm")"; y="$(stat "$2" ".final_pose_error.$3.y_mm")"
  t="$(stat "$2" ".final_pose_error.$3.theta_deg")"; a="$(stat "$2" ".ate_rmse_m.$3")"
  echo "| $1 | $(fmtstat "$x" 10) | $(fmtstat "$y" 10) | $(fmtstat "$t" 100) | $(fmtstat "$a" 1000) |"
}
echo
echo "**Monte Carlo, home_like over seeds $first_seed..$last_seed** (median / worst over seeds)"
echo
echo "| estimate | x_err [mm] | y_err [mm] | theta_err [deg] | ATE RMSE [m] |"
echo "|---|---|---|---|---|"
mc_row "odometry" default odometry
mc_row "sonarslam EKF (points + lines)" default ekf
mc_row "MRPT stock (points only)" default mrpt_stock
mc_row "sonarslam EKF, lines off (points only)" lines_off ekf
mc_row "sonarslam EKF, points off (lines only)" points_off ekf

# The issue's goals, checked per seed.
ratio="$(jq -s '[.[] | ((.final_pose_error.odometry.x_mm|.*.) + (.final_pose_error.odometry.y_mm|.*.) | sqrt) /
                        ((.final_pose_error.ekf.x_mm|.*.) + (.final_pose_error.ekf.y_mm|.*.) | sqrt)] | min' $(all default))"
# The point updates' innovations inside 2 sigma alone: with point readings (the default) the
# update's own bound holds every reading by its gate and count; walls' readings are gated.
inside="$(stat default .innovation.within_2sigma_alone.points)"
ahead="$(jq -s '[.[] | select(((.final_pose_error.ekf.x_mm|.*.) + (.final_pose_error.ekf.y_mm|.*.)) <
                                ((.final_pose_error.mrpt_stock.x_mm|.*.) + (.final_pose_error.mrpt_stock.y_mm|.*.)))] | length' $(all default))"
ate_ahead="$(jq -s '[.[] | select(.ate_rmse_m.ekf < .ate_rmse_m.mrpt_stock)] | length' $(all default))"
nees="$(stat default .nees.mean)"
# Monte-Carlo NEES: each step's NEES averaged over the seeds, against the two-sided 95 %
# interval of a mean of `seeds` chi-square(3) values (table_setup.sh).
mc_nees="$(monte_carlo_figures $(for f in $(all default); do echo "$(dirname "$f")/nees.csv"; done))"
IFS=, read -r mc_mean mc_inside mc_lo mc_hi <<<"$mc_nees"
echo
echo "| goal (issue 4) | measured | met |"
echo "|---|---|---|"
echo "| every seed: EKF final position error at least 5x smaller than odometry's | smallest ratio $(jq -n "$ratio*10|round/10") | $(jq -rn "if $ratio >= 5 then \"yes\" else \"no\" end") |"
x="$(stat default .final_pose_error.ekf.x_mm)"; y="$(stat default .final_pose_error.ekf.y_mm)"; t="$(stat default .final_pose_error.ekf.theta_deg)"
echo "| median final error within 50 mm in x and y and 1 deg in heading | $(jq -r '.median*10|round/10' <<<"$x") mm, $(jq -r '.median*10|round/10' <<<"$y") mm, $(jq -r '.median*100|round/100' <<<"$t") deg | $(jq -rn --argjson x "$x" --argjson y "$y" --argjson t "$t" 'if $x.median <= 50 and $y.median <= 50 and $t.median <= 1 then "yes" else "no" end') |"
echo "| point innovations inside 2 sigma (each alone) at least 90% | median $(jq -r '.median*10000|round/10000' <<<"$inside"), lowest $(jq -s '[.[] | .innovation.within_2sigma_alone.points] | min*10000|round/10000' $(all default)) | $(jq -rs 'if ([.[] | .innovation.within_2sigma_alone.points] | min) >= 0.9 then "yes" else "no" end' $(all default)) |"
echo "| points+lines ahead of the stock points-only peer | final position error smaller on $ahead of $seeds seeds, ATE smaller on $ate_ahead of $seeds | $([[ $ahead -gt $((seeds / 2)) ]] && echo yes || echo no) |"
echo
echo "Robot pose NEES (3 dof): mean over each run's steps, median / worst over seeds" \
     "$(fmtstat "$nees" 100); Monte-Carlo average per step over $seeds seeds: mean $mc_mean, inside" \
     "its 95% interval [$mc_lo, $mc_hi] on $mc_inside of the steps."

# ---- pioneer_corridor ------------------------------------------------------------------------
pc_seed="$(scenario_seed pioneer_corridor)"
run pioneer_corridor "$pc_seed" default "$(config_for pioneer_corridor)" --baseline mrpt
j="$(m pioneer_corridor "$pc_seed" default)"
echo
echo "**pioneer_corridor (seed $pc_seed, $(jq -r .steps "$j") steps, Pioneer P3-DX ring, non-uniform, sequential firing; config/pioneer_p3dx.ini)**"
echo
echo "| estimate | x_err [mm] | y_err [mm] | theta_err [deg] | ATE RMSE [m] | RPE [m/m] |"
echo "|---|---|---|---|---|---|"
row "odometry" odometry
row "sonarslam EKF (points + lines)" ekf
row "MRPT stock (points only)" mrpt_stock
echo
echo "Innovations inside 2 sigma: features $(r .innovation.within_2sigma "$j" 10000), each alone points" \
     "$(r .innovation.within_2sigma_alone.points "$j" 10000), lines $(r .innovation.within_2sigma_alone.lines "$j" 10000); NEES mean $(r .nees.mean "$j" 100);" \
     "map: $(jq -r .landmarks.points "$j") points, $(jq -r .landmarks.lines "$j") lines" \
     "(stock: $(jq -r .landmarks.mrpt_stock_points "$j") points); updates: $(jq -r .associations.point_updates "$j") point," \
     "$(jq -r .associations.line_updates "$j") line."
