#!/usr/bin/env bash
# A tunnelfly-sweep split into SHARDS processes on this machine, then merged: the same files as one
# run of the same plan (tests/integration/flight/sweep_shards_test.cpp), with a crashed process
# costing only its shard. GNU parallel runs the shards when it is installed (Debian: parallel;
# its --joblog records each shard's exit status and run time), else xargs -P.
#   SHARDS=8 JOBS=2 OUT=out/study bash deploy/run-sweep-shards.sh --mode mission --open-world none \
#     --world straight --speeds 0.1:2.5:0.1 --seeds 10
# Everything after the script name is the sweep's plan (never --out, --shard or --jobs).
# SHARDS (default 4): how many shards; JOBS (default 2): how many run at once; OUT (default
# out/sweep): OUT/shard-K/ per shard and OUT/merged/ with the reports; BUILD_DIR: the build.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sweep="${BUILD_DIR:-$here/build}/vehicle/app/sweep/tunnelfly-sweep"
shards="${SHARDS:-4}"
jobs="${JOBS:-2}"
out="${OUT:-$here/out/sweep}"
for arg in "$@"; do
  case "$arg" in
    --out*|--shard*|--jobs*|--merge*)
      echo "run-sweep-shards.sh: $arg is set by this script; give the plan only" >&2
      exit 2 ;;
  esac
done
[[ -x "$sweep" ]] || { echo "run-sweep-shards.sh: no $sweep (bash deploy/build.sh first)" >&2; exit 2; }
mkdir -p "$out"

# One shard: its own folder and log, so a failure is easy to find and to run again alone.
run_shard() {
  local k="$1"; shift
  "$sweep" "$@" --quiet --shard "$k/$shards" --out "$out/shard-$k" > "$out/shard-$k.log" 2>&1
}
export -f run_shard
export sweep shards out

if command -v parallel >/dev/null; then
  # -q: the plan's arguments reach the sweep as given (no second word splitting by a shell).
  seq 1 "$shards" | parallel --will-cite -q -j "$jobs" --joblog "$out/joblog.tsv" run_shard {} "$@"
else
  seq 1 "$shards" | xargs -P "$jobs" -I{} bash -c 'run_shard "$@"' _ {} "$@"
fi

dirs=()
for k in $(seq 1 "$shards"); do dirs+=("$out/shard-$k"); done
"$sweep" --merge "${dirs[@]}" --out "$out/merged"
echo "merged $shards shards: $out/merged/summary.md, $out/merged/plots/index.html"
