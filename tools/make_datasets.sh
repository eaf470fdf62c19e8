#!/usr/bin/env bash
# Regenerates the committed rawlogs datasets/<name>.rawlog from datasets/scenarios/<name>.ini
# with each scenario's own seed. A test (DatasetsRegenerate) checks that the committed files
# are what this script produces.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh > /dev/null
for scenario in datasets/scenarios/*.ini; do
  name=$(basename "$scenario" .ini)
  build/bin/sonarslam simulate --scenario "$scenario" --out "datasets/$name.rawlog"
done
