# Sourced by the table scripts (tools/*_table*.sh): sets repo, build (from the first argument,
# default build/), sonarslam (the program, which must be built) and work (a temporary folder
# removed on exit), and checks for jq, which reads the JSON results.
script_name="$(basename "$0")"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
sonarslam="$build/bin/sonarslam"
[[ -x "$sonarslam" ]] || { echo "$script_name: $sonarslam not built" >&2; exit 2; }
command -v jq >/dev/null || { echo "$script_name: needs jq" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# The configuration a committed scenario's ring needs: the simulated Pioneers (the hall's too)
# fire their rings as ARIA does (config/pioneer_p3dx.ini), the others at once
# (config/default.ini).
config_for() {
  case "$1" in
    pioneer_* | hall) echo "$repo/config/pioneer_p3dx.ini" ;;
    *) echo "$repo/config/default.ini" ;;
  esac
}

# calibrated_config CONFIG RAWLOG OUT [GROWTH]: CONFIG with the sections `sonarslam calibrate`
# fits on RAWLOG against its ground truth (issue 12 item 8: [odometry_noise], and [slam]'s turn
# scale prior) merged in: each key it writes replaces CONFIG's in the same section, or is added
# at the section's end (a new section at the file's end). GROWTH (linear or random_walk) is the
# form to fit, `calibrate --growth`; default: CONFIG's. The fitted sections alone are kept as
# OUT.noise.ini. calibrate's table goes to stderr.
calibrated_config() {
  local config=$1 rawlog=$2 out=$3 growth=${4:-}
  "$sonarslam" calibrate --rawlog "$rawlog" --config "$config" ${growth:+--growth "$growth"} \
    --out "$out.noise.ini" >&2
  awk '
    function key(line) { sub(/[ \t]*=.*/, "", line); return line }
    function flush(   k) { for (k in fit) if (index(k, section SUBSEP) == 1 && !(k in done)) {
                             print substr(k, length(section) + 2) " = " fit[k]; done[k] = 1 } }
    FNR == NR { if ($0 ~ /^\[/) s = $0; else if ($0 ~ /^[a-z_]+[ \t]*=/) {
                  v = $0; sub(/^[^=]*=[ \t]*/, "", v); fit[s SUBSEP key($0)] = v; sections[s] = 1 }
                next }
    /^\[/ { flush(); section = $0; seen[section] = 1; print; next }
    /^[a-z_]+[ \t]*=/ && ((section SUBSEP key($0)) in fit) {
      k = section SUBSEP key($0); print key($0) " = " fit[k]; done[k] = 1; next }
    { print }
    END { flush(); for (s in sections) if (!(s in seen)) { print ""; print s; section = s; flush() } }
  ' "$out.noise.ini" "$config" > "$out"
  grep -q '^sigma_xy_per_m' "$out" ||
    { echo "$script_name: calibrate wrote no [odometry_noise] section" >&2; exit 1; }
}

# monte_carlo_figures NEES_CSV...: the Monte-Carlo robot-pose NEES of runs of one scenario
# (each step's NEES, the third column of nees.csv, averaged over the runs) against the 95 %
# interval of a mean of that many chi-square(3) values, chi2(3M)/M (Wilson-Hilferty quantiles),
# as "mean,share of the steps inside,lower,upper".
monte_carlo_figures() {
  paste -d, "$@" > "$work/nees_all.csv"
  awk -F, -v M="$#" '
    function q(z, k) { return k * (1 - 2 / (9 * k) + z * sqrt(2 / (9 * k)))^3 }
    NR > 1 { s = 0; for (i = 3; i <= NF; i += 3) s += $i; mean = s / M; total += mean; n++;
             if (mean >= lo && mean <= hi) inside++ }
    BEGIN { lo = q(-1.959964, 3 * M) / M; hi = q(1.959964, 3 * M) / M }
    END { printf "%.2f,%.3f,%.2f,%.2f", total / n, inside / n, lo, hi }' "$work/nees_all.csv"
}

# monte_carlo_nees LABEL NEES_CSV...: monte_carlo_figures as one line.
monte_carlo_nees() {
  local label=$1 mean inside lo hi; shift
  IFS=, read -r mean inside lo hi <<<"$(monte_carlo_figures "$@")"
  printf "\nMonte-Carlo NEES, %s: mean %s, inside its 95%% interval [%s, %s] on %s of the steps\n" \
    "$label" "$mean" "$lo" "$hi" "$inside"
}

# median_worst KEY SCALE FILES...: "median / largest" of the JSON KEY over the files, rounded
# to 1/SCALE.
median_worst() {
  local key=$1 scale=$2; shift 2
  jq -rs "[.[] | $key] | sort | ((.[(length-1)/2|floor] + .[length/2|floor]) / 2 * $scale | round / $scale | tostring)
          + \" / \" + (max * $scale | round / $scale | tostring)" "$@"
}

# seeds_and_cache FIRST LAST: sets first and last (defaults 1 and 10; a bad range exits) and
# cache, where the simulated logs go (RAWLOG_CACHE, else the temporary folder).
seeds_and_cache() {
  first="${1:-1}"
  last="${2:-10}"
  (( first >= 1 && last >= first )) || { echo "$script_name: bad seed range" >&2; exit 2; }
  cache="${RAWLOG_CACHE:-$work}"
  mkdir -p "$cache"
}
