#!/usr/bin/env bash
# One shard of a tunnelfly-sweep per Slurm array task. Submit the array, then the merge after it:
#   SWEEP_OUT=$PWD/out/study SWEEP_SHARDS=50 SWEEP_ARGS="--mode mission --open-world none \
#     --world straight --speeds 0.1:2.5:0.1 --seeds 10" \
#     sbatch --array=1-50 --export=ALL deploy/slurm/sweep-array.sbatch
#   sbatch --dependency=afterany:<array job id> --export=ALL deploy/slurm/sweep-merge.sbatch
# Each task flies flights k, k+N, k+2N, ... of the plan (N = the array's size), so slow and fast
# speeds spread evenly; a task that dies loses only its shard: run that index again
# (sbatch --array=7 with the same SWEEP_SHARDS), then merge.
# TUNNELFLY_BUILD: the build folder on the shared file system (default ./build).
#SBATCH --job-name=tunnelfly-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=tunnelfly-sweep-%A_%a.log
set -euo pipefail
: "${SWEEP_OUT:?set SWEEP_OUT to a folder on the shared file system}"
: "${SWEEP_ARGS:?set SWEEP_ARGS to the sweep plan (no --out, --shard or --jobs)}"
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=1-N}"
sweep="${TUNNELFLY_BUILD:-$PWD/build}/vehicle/app/sweep/tunnelfly-sweep"
# The shard count is given, not read from the array's size: a re-run of one index is an array
# of one task.
count="${SWEEP_SHARDS:?set SWEEP_SHARDS to the number of shards (the array 1-N of the first run)}"
# shellcheck disable=SC2086  # SWEEP_ARGS is a list of options
"$sweep" $SWEEP_ARGS --quiet --shard "$SLURM_ARRAY_TASK_ID/$count" \
  --out "$SWEEP_OUT/shard-$SLURM_ARRAY_TASK_ID"
