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

# The configuration a committed scenario's ring needs: the simulated Pioneers fire their rings
# as ARIA does (config/pioneer_p3dx.ini), the others at once (config/default.ini).
config_for() {
  case "$1" in
    pioneer_*) echo "$repo/config/pioneer_p3dx.ini" ;;
    *) echo "$repo/config/default.ini" ;;
  esac
}
