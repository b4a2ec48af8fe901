#!/usr/bin/env bash
# Whole missions of this tree's vehicle side by side with a baseline build of another revision:
# the same worlds and seeds flown alternately (baseline, this, baseline, this, ...) so a drifting
# machine speed hits both alike; prints the median real-time factor of each and their ratio, per
# world, and the outcomes (a speed-up that changes what flies is no speed-up).
#   bash tests/bench/app/mission_vs_baseline.sh [REV] [RUNS] [WORLDS]
#   REV     baseline revision (default b868b2b: before issue 13), built once into build-baseline/
#   RUNS    missions per world and side (default 3, seeds 1..RUNS)
#   WORLDS  default "straight curved_2 vent_1"
# PIN=0 runs everything on CPU 0 (taskset -c 0): the one-core figure. BASE_BIN=path flies that
# vehicle binary as the baseline instead of building REV.
set -euo pipefail
export LC_ALL=C  # printf %f and sort -g read '.' decimals
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
rev="${1:-b868b2b}"
runs="${2:-3}"
worlds="${3:-straight curved_2 vent_1}"
new_bin="${NEW_BIN:-$here/build/vehicle/app/tunnelfly-vehicle}"
base_src="$here/build-baseline/src"
base_bin="${BASE_BIN:-$here/build-baseline/build/vehicle/app/tunnelfly-vehicle}"
pin=()
if [[ -n "${PIN:-}" ]]; then pin=(taskset -c "$PIN"); fi

if [[ -z "${BASE_BIN:-}" &&
      ( ! -x "$base_bin" || "$(cat "$here/build-baseline/rev" 2>/dev/null)" != "$rev" ) ]]; then
  echo "building the baseline $rev into build-baseline/ (once)" >&2
  rm -rf "$here/build-baseline"
  mkdir -p "$here/build-baseline"
  git -C "$here" archive --format=tar "$rev" | tar -x -C "$(mkdir -p "$base_src" && echo "$base_src")"
  cmake -S "$base_src" -B "$here/build-baseline/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$here/build-baseline/build" -j"${JOBS:-2}" --target tunnelfly-vehicle >/dev/null
  echo "$rev" > "$here/build-baseline/rev"
fi

tmp_base=$(mktemp) tmp_new=$(mktemp)
trap 'rm -f "$tmp_base" "$tmp_new"' EXIT

# One mission's summary fields: realtime_factor outcome replan_p99_ms mapping_p50_ms. A failed
# flight exits 1 with its summary printed: that outcome is what this script is for, so it is kept.
fly() {
  local out
  out=$(${pin[@]+"${pin[@]}"} "$1" --world "$2" --speed 1.0 --seed "$3" --auto-confirm --no-dds \
    2>/dev/null) || true
  tail -n 1 <<<"$out" | python3 -c '
import json, sys
try:
    d = json.loads(sys.stdin.read())
    print(d["realtime_factor"], d["outcome"], d["replan_ms"]["p99"], d["mapping_ms"]["p50"])
except (ValueError, KeyError):
    print("nan no_summary nan nan")'
}

median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

printf '%-9s %-26s %-26s %s\n' world "baseline $rev" "this tree" "ratio (this/baseline)"
for w in $worlds; do
  : > "$tmp_base"
  : > "$tmp_new"
  for seed in $(seq 1 "$runs"); do
    fly "$base_bin" "$w" "$seed" >> "$tmp_base"
    fly "$new_bin" "$w" "$seed" >> "$tmp_new"
  done
  rb=$(cut -d' ' -f1 "$tmp_base" | median)
  rn=$(cut -d' ' -f1 "$tmp_new" | median)
  ob=$(cut -d' ' -f2 "$tmp_base" | sort | uniq -c | tr -s ' ' | tr '\n' ',')
  on=$(cut -d' ' -f2 "$tmp_new" | sort | uniq -c | tr -s ' ' | tr '\n' ',')
  printf '%-9s RTF %5.2fx (%-12s) RTF %5.2fx (%-12s) %.2fx\n' "$w" "$rb" "$ob" "$rn" "$on" \
    "$(python3 -c "print($rn / $rb if $rb > 0 else float('nan'))")"
  printf '%-9s replan p99 %s ms, mapping p50 %s ms (medians)  |  replan p99 %s ms, mapping p50 %s ms\n' "" \
    "$(cut -d' ' -f3 "$tmp_base" | median)" "$(cut -d' ' -f4 "$tmp_base" | median)" \
    "$(cut -d' ' -f3 "$tmp_new" | median)" "$(cut -d' ' -f4 "$tmp_new" | median)"
done
