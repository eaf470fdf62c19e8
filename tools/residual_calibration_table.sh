#!/usr/bin/env bash
# The docs/calibration.md table for `sonarslam calibrate --reference smoother` (a log without ground
# truth; issue 12 item 8): on home_like, poles and pioneer_office seeds 1 and 2, `sonarslam
# slam` with the scenario's config, then the calibration on the smoother's residuals, beside
# the calibration against the log's truth; then the EKF on pioneer_office seeds 3-10 with
# config/pioneer_p3dx.ini as it is and with what seed 1's smoother calibration fitted (the
# [odometry_noise] section, the reading noise it writes commented out, both). Markdown on
# stdout, progress on stderr.
#
#   tools/residual_calibration_table.sh [BUILD_DIR]
#
# RAWLOG_CACHE=DIR keeps (and reuses) the simulated pioneer_office logs there.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
command -v python3 >/dev/null || { echo "$script_name: needs python3" >&2; exit 2; }
cache="${RAWLOG_CACHE:-$work}"
mkdir -p "$cache"

pioneer_log() {  # pioneer_log SEED: the simulated pioneer_office log of that seed (made once)
  local rawlog="$cache/pioneer_office-$1.rawlog"
  [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/pioneer_office.ini" \
    --seed "$1" --out "$rawlog" >&2
  echo "$rawlog"
}

# number AFTER FILE: the number that follows the text AFTER in FILE (its first occurrence).
number() { grep -o -m1 -- "$1 *-\?[0-9.e+-]*" "$2" | head -1 | sed "s/^$1 *//"; }
# fitted KEY FILE: the fitted column of a sigma's row of calibrate's table, "kept" when kept.
fitted() {
  awk -v key="$1" '$1 == key { print ($0 ~ /\(kept/) ? "kept" : $3; exit }' "$2"
}

echo "| log | turn scale error: smoother / truth fit | heading drift [rad/m]: smoother / truth fit | sigma_theta_per_m: smoother / truth fit | sigma_xy_per_m, sigma_theta_per_rad: smoother | reading sigma at 0.5 / 1 / 2 m [mm]: smoother fit | solves |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
row() {  # row NAME RAWLOG CONFIG
  local name=$1 rawlog=$2 config=$3 dir="$work/$1"
  echo "$script_name: $name" >&2
  "$sonarslam" slam --rawlog "$rawlog" --config "$config" --out "$dir/run" > /dev/null
  "$sonarslam" calibrate --rawlog "$rawlog" --reference smoother --slam "$dir/run" \
    --out "$dir/smoother.ini" > "$dir/smoother.txt" 2> /dev/null
  "$sonarslam" calibrate --rawlog "$rawlog" --config "$config" > "$dir/truth.txt"
  local a b
  a=$(number "; range_std_m =" "$dir/smoother.ini")
  b=$(number "; range_std_fraction =" "$dir/smoother.ini")
  printf "| %s | %s / %s | %s / %s | %s / %s | %s, %s | %s | %s |\n" "$name" \
    "$(number "turn scale error" "$dir/smoother.txt")" "$(number "turn scale error" "$dir/truth.txt")" \
    "$(number "heading drift" "$dir/smoother.txt")" "$(number "heading drift" "$dir/truth.txt")" \
    "$(fitted sigma_theta_per_m "$dir/smoother.txt")" "$(fitted sigma_theta_per_m "$dir/truth.txt")" \
    "$(fitted sigma_xy_per_m "$dir/smoother.txt")" "$(fitted sigma_theta_per_rad "$dir/smoother.txt")" \
    "$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.1f / %.1f / %.1f", 1000 * (a + 0.5 * b), 1000 * (a + b), 1000 * (a + 2 * b) }')" \
    "$(grep -o -m1 '^[0-9]* smoother solves, [a-zA-Z ]*' "$dir/smoother.txt")"
}
row home_like "$repo/datasets/home_like.rawlog" "$repo/config/default.ini"
row poles "$repo/datasets/poles.rawlog" "$repo/config/default.ini"
row "pioneer_office seed 1" "$(pioneer_log 1)" "$repo/config/pioneer_p3dx.ini"
row "pioneer_office seed 2" "$(pioneer_log 2)" "$repo/config/pioneer_p3dx.ini"
echo
echo "The simulator's reading noise, hypot(0.002, 0.005 d): 3.2 / 5.4 / 10.2 mm."

# The EKF with seed 1's fit: the file's sections with the fitted keys put in.
fit="$work/pioneer_office seed 1/smoother.ini"
merge() {  # merge OUT WHAT: config/pioneer_p3dx.ini with the fit's odometry and/or reading keys
  python3 - "$repo/config/pioneer_p3dx.ini" "$fit" "$1" "$2" <<'PY'
import re, sys
base, fit, out, what = sys.argv[1:5]
keys, section = {}, None
for line in open(fit):
    odometry = not line.startswith(";")
    line = line if odometry else line[2:]
    m = re.match(r"\[(.+)\]", line)
    if m: section = m.group(1); continue
    m = re.match(r"([a-z_]+) = (.*)", line)
    if m and section and ((odometry and "odometry" in what) or (not odometry and "range" in what)):
        keys[(section, m.group(1))] = m.group(2)
lines, section, seen = [], None, set()
def rest():
    for (s, k), v in keys.items():
        if s == section and (s, k) not in seen: lines.append(f"{k} = {v}\n"); seen.add((s, k))
for line in open(base):
    m = re.match(r"\[(.+)\]", line)
    if m: rest(); section = m.group(1)
    m = re.match(r"([a-z_]+)\s*=", line)
    if m and (section, m.group(1)) in keys:
        line = f"{m.group(1)} = {keys[(section, m.group(1))]}\n"; seen.add((section, m.group(1)))
    lines.append(line)
rest()
for (s, k), v in keys.items():
    if (s, k) not in seen: lines.append(f"[{s}]\n{k} = {v}\n"); seen.add((s, k))
open(out, "w").writelines(lines)
PY
}
merge "$work/odometry.ini" odometry
merge "$work/range.ini" range
merge "$work/both.ini" odometry+range
echo
echo "EKF on pioneer_office seeds 3-10 with seed 1's smoother calibration: median EKF ATE [m] / median robot NEES (3 when consistent) / worst NEES"
echo
echo "| configuration | ATE | NEES | worst NEES |"
echo "| --- | --- | --- | --- |"
for variant in file odometry range both; do
  config="$repo/config/pioneer_p3dx.ini"
  [[ $variant == file ]] || config="$work/$variant.ini"
  metrics=()
  for seed in 3 4 5 6 7 8 9 10; do
    echo "$script_name: $variant, seed $seed" >&2
    "$sonarslam" slam --rawlog "$(pioneer_log "$seed")" --config "$config" --out "$work/ekf-$variant-$seed" > /dev/null
    metrics+=("$work/ekf-$variant-$seed/metrics.json")
  done
  label=$variant
  case $variant in
    file) label="config/pioneer_p3dx.ini" ;;
    odometry) label="+ fitted [odometry_noise]" ;;
    range) label="+ fitted reading noise" ;;
    both) label="+ both" ;;
  esac
  printf "| %s | %s | %s | %s |\n" "$label" \
    "$(median_worst .ate_rmse_m.ekf 1000 "${metrics[@]}" | cut -d' ' -f1)" \
    "$(median_worst .nees.mean 10 "${metrics[@]}" | cut -d' ' -f1)" \
    "$(median_worst .nees.mean 10 "${metrics[@]}" | cut -d' ' -f3)"
done
