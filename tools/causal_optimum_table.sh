#!/usr/bin/env bash
# The causal optimum table (docs/offline-optimum.md, "The causal optimum"): how far the EKF is from the best any
# filter with its measurements and associations could do, and how far that is from the
# smoother over the whole run. `sonarslam run` per seed with the scenario's configuration
# (config_for) and [smoother] causal_every_steps = EVERY; per seed the ATE over the sampled
# steps of the EKF, the causal optimum, the smoother and (simulated logs) the causal optimum
# and the smoother with the true associations; medians over the seeds, and the medians of the
# per-seed ratios. A second table: the relative pose error per metre of the odometry, the EKF,
# the causal optimum and the smoother over the sampled steps (EVERY 1: every step), whether the
# EKF's local motion is worse than the odometry's where no filter's need be. Markdown on
# stdout, progress on stderr.
#
#   tools/causal_optimum_table.sh [BUILD_DIR] [FIRST_SEED] [LAST_SEED] [SCENARIO] [EVERY] [CONFIG]
#   (defaults: build, 1, 10, home_like, 100, the scenario's configuration)
#
# RAWLOG_CACHE=DIR keeps (and reuses) the simulated logs there (as SCENARIO-SEED.rawlog);
# JOBS=N runs N seeds at once (default 2). Each seed costs two solves per sample (with the EKF's
# associations and with the true ones): home_like every 100 steps about 90 s.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/table_setup.sh"
seeds_and_cache "${2:-}" "${3:-}"
scenario="${4:-home_like}"
every="${5:-100}"
(( every >= 1 )) || { echo "$script_name: EVERY must be at least 1" >&2; exit 2; }
[[ -f "$repo/datasets/scenarios/$scenario.ini" ]] ||
  { echo "$script_name: no scenario datasets/scenarios/$scenario.ini" >&2; exit 2; }

# The scenario's configuration with the causal optimum on: default.ini has the key, an
# overlay such as pioneer_p3dx.ini gets it in its [smoother] section (or a new one).
base="${6:-$(config_for "$scenario")}"
[[ -f "$base" ]] || { echo "$script_name: no configuration $base" >&2; exit 2; }
config="$work/causal.ini"
if grep -q '^causal_every_steps = ' "$base"; then
  sed "s/^causal_every_steps = .*/causal_every_steps = $every/" "$base" > "$config"
elif grep -q '^\[smoother\]$' "$base"; then
  sed "s/^\[smoother\]$/[smoother]\ncausal_every_steps = $every/" "$base" > "$config"
else
  { cat "$base"; printf '\n[smoother]\ncausal_every_steps = %s\n' "$every"; } > "$config"
fi
grep -qx "causal_every_steps = $every" "$config" ||
  { echo "$script_name: could not set causal_every_steps in a copy of $base" >&2; exit 2; }

for seed in $(seq "$first" "$last"); do
  rawlog="$cache/$scenario-$seed.rawlog"
  [[ -f "$rawlog" ]] || "$sonarslam" simulate --scenario "$repo/datasets/scenarios/$scenario.ini" \
    --seed "$seed" --out "$rawlog" > /dev/null
done
export sonarslam cache scenario config work script_name
seq "$first" "$last" | xargs -P "${JOBS:-2}" -I{} bash -c '
  echo "$script_name: $scenario seed {}" >&2
  "$sonarslam" run "$cache/$scenario-{}.rawlog" --config "$config" --out "$work/run-{}" \
    > "$work/run-{}.log" 2>&1 || { cat "$work/run-{}.log" >&2; exit 255; }'

files=()
for seed in $(seq "$first" "$last"); do files+=("$work/run-$seed/metrics.json"); done
median() {
  jq -s "map($1) | sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end * $2 | round / $2" "${files[@]}"
}
a='.causal_optimum.ate_rmse_m'
echo "| $scenario, seeds $first-$last, every $every steps, medians | EKF ATE [mm] | causal optimum [mm] | smoother [mm] | causal, true associations [mm] | smoother, true associations [mm] | EKF / causal (highest) | causal / smoother | EKF / smoother | EKF / causal, true associations |"
echo "|---|---|---|---|---|---|---|---|---|---|"
oracle_causal=$(jq -s "map(select($a.smoother_oracle_causal != null)) | length" "${files[@]}")
or_dash() { if (( oracle_causal == ${#files[@]} )); then median "$1" "$2"; else echo -; fi; }
echo "| $(basename "$base") | $(median "$a.ekf * 1000" 10) | $(median "$a.smoother_causal * 1000" 10)" \
     "| $(median "$a.smoother * 1000" 10) | $(or_dash "$a.smoother_oracle_causal * 1000" 10)" \
     "| $(or_dash "$a.smoother_oracle * 1000" 10) | $(median "$a.ekf / $a.smoother_causal" 100)" \
     "($(jq -s "map($a.ekf / $a.smoother_causal) | max * 100 | round / 100" "${files[@]}"))" \
     "| $(median "$a.smoother_causal / $a.smoother" 100) | $(median "$a.ekf / $a.smoother" 100)" \
     "| $(or_dash "$a.ekf / $a.smoother_oracle_causal" 100) |"
echo
# The relative pose error per metre over the pairs of sampled steps 1 m apart, the odometry's
# on the same steps: with EVERY 1 each is the run's RPE (metrics.json's rpe_per_m).
r='.causal_optimum.rpe_per_m'
echo "| $scenario, seeds $first-$last, every $every steps, medians | odometry RPE [mm/m] | EKF RPE [mm/m] | causal optimum RPE [mm/m] | smoother RPE [mm/m] | EKF / odometry (highest) | causal optimum / odometry (highest) | EKF / causal optimum |"
echo "|---|---|---|---|---|---|---|---|"
highest() { jq -s "map($1) | max * 100 | round / 100" "${files[@]}"; }
echo "| $(basename "$base") | $(median "$r.odometry * 1000" 100) | $(median "$r.ekf * 1000" 100)" \
     "| $(median "$r.smoother_causal * 1000" 100) | $(median "$r.smoother * 1000" 100)" \
     "| $(median "$r.ekf / $r.odometry" 100) ($(highest "$r.ekf / $r.odometry"))" \
     "| $(median "$r.smoother_causal / $r.odometry" 100) ($(highest "$r.smoother_causal / $r.odometry"))" \
     "| $(median "$r.ekf / $r.smoother_causal" 100) |"
