#!/usr/bin/env bash
# Merges the shards deploy/slurm/sweep-array.sbatch wrote under SWEEP_OUT into SWEEP_OUT/merged
# (summary, robustness report, plots). Refuses, naming the shard, when one is missing or belongs to
# another sweep: run that array index again and resubmit this job.
#SBATCH --job-name=tunnelfly-sweep-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=tunnelfly-sweep-merge-%j.log
set -euo pipefail
: "${SWEEP_OUT:?set SWEEP_OUT to the folder the array wrote}"
sweep="${TUNNELFLY_BUILD:-$PWD/build}/vehicle/app/sweep/tunnelfly-sweep"
shopt -s nullglob
dirs=("$SWEEP_OUT"/shard-*/)
(( ${#dirs[@]} > 0 )) || { echo "no shard folders under $SWEEP_OUT" >&2; exit 2; }
"$sweep" --merge "${dirs[@]}" --out "$SWEEP_OUT/merged"
