#!/usr/bin/env bash
# The estimator's experiments of docs/estimation.md, from a built tree (bash deploy/build.sh
# first), on the default estimator (the VIO). Each writes robustness.md (with its "Estimation per
# speed" table) + robustness.csv under ${OUT:-out/estimation}/<study>/.
#   perception: the paper's Fig. 5 experiment: the straight tunnel at 0.1-2.5 m/s x 10 seeds,
#               minimum tracked features and estimate error per speed (~40 min on 2 cores)
#   accuracy:   every catalogue world at 0.5 / 1.0 / 1.5 m/s x 5 seeds: RMSE and drift (~45 min)
#   STUDIES="perception" bash deploy/run-estimation-study.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
out="${OUT:-$here/out/estimation}"
jobs="${JOBS:-2}"
sweep="$build_dir/vehicle/app/sweep/tunnelfly-sweep"
mission=(--mode mission --open-world none --jobs "$jobs" --quiet)
perception() {
  "$sweep" "${mission[@]}" --world straight --speeds "${PERCEPTION_SPEEDS:-0.1,0.3,0.5,1.0,1.5,2.0,2.5}" \
    --seeds "${PERCEPTION_SEEDS:-10}" --out "$out/perception"
}
accuracy() {
  for w in ${ACCURACY_WORLDS:-straight curved_1 curved_2 curved_3 vent_1 vent_2}; do
    "$sweep" "${mission[@]}" --world "$w" --speeds 0.5,1.0,1.5 --seeds "${ACCURACY_SEEDS:-5}" \
      --out "$out/accuracy/$w"
  done
}
for s in ${STUDIES:-perception accuracy}; do
  echo "run-estimation-study: $s -> $out"
  "$s"
done
