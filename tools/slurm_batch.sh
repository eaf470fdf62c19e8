#!/usr/bin/env bash
# A sonarslam batch as a Slurm job array: array task i runs shard i of N (N = the array's size),
# every shard writing into the same batch folder on the shared file system.
#
#   sbatch --array=0-9 tools/slurm_batch.sh OUT INPUT... [BATCH OPTIONS]
#   # when every task has ended (or: sbatch --dependency=afterok:<array job id> ...):
#   build/bin/sonarslam batch-merge OUT --out OUT
#
# INPUT and BATCH OPTIONS are those of `sonarslam batch` (rawlogs, folders, @manifest, --config,
# --sweep ...); every task must be given the same ones, so that they share one job list. A task
# that is requeued or re-submitted skips the jobs its shard already completed. Each task runs
# --jobs = the CPUs Slurm gave it. SONARSLAM names the program (default build/bin/sonarslam of
# this checkout).
#SBATCH --job-name=sonarslam-batch
#SBATCH --cpus-per-task=2
#SBATCH --output=sonarslam-batch-%A_%a.out
set -euo pipefail

if [[ $# -lt 2 ]]; then
  echo "usage: sbatch --array=0-(N-1) $0 OUT INPUT... [BATCH OPTIONS]" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task: submit with sbatch --array=0-(N-1)}"
count="${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is not set}"
if [[ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 || "${SLURM_ARRAY_TASK_MAX:-$((count - 1))}" != $((count - 1)) ]]; then
  echo "$0: the array must be 0-$((count - 1)) without gaps (shards are numbered from 0)" >&2
  exit 2
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sonarslam="${SONARSLAM:-$here/build/bin/sonarslam}"
out="$1"
shift
exec "$sonarslam" batch "$@" --out "$out" --shard "$SLURM_ARRAY_TASK_ID/$count" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
