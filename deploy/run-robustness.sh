#!/usr/bin/env bash
# The robustness matrices of docs/robustness.md, from a built tree (bash deploy/build.sh first).
# Each writes robustness.md + robustness.csv (and failures/ with replayable artefacts) under
# ${OUT:-out/robustness}/<matrix>/. About 1.5 hours on a 2-core machine; MATRICES picks some:
#   MATRICES="generated fresh catalogue speeds perturbation floatlevel" bash deploy/run-robustness.sh
# BUILD_DIR selects the build to fly (the float-level check flies a second build configuration).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
out="${OUT:-$here/out/robustness}"
jobs="${JOBS:-2}"
sweep="$build_dir/vehicle/app/sweep/tunnelfly-sweep"
# Generator seed of the evaluation set: never used to tune anything (tuning used 77, 1001, 1002).
gen_seed=31337
mission=(--mode mission --open-world none --jobs "$jobs" --quiet)

generated() {
  "$sweep" "${mission[@]}" --generate 300 --gen-seed "$gen_seed" --speeds 1.0 --seeds 1 \
    --out "$out/generated"
}

# A second evaluation set from a generator seed first flown in session 5: seed 31337's failures
# have been looked at (and yaw_preview chosen on three of them), so this one is the unseen check.
fresh() {
  "$sweep" "${mission[@]}" --generate 150 --gen-seed 27182 --speeds 1.0 --seeds 1 \
    --out "$out/fresh"
}

catalogue() {
  for w in straight curved_1 curved_2 curved_3 vent_1 vent_2; do
    "$sweep" "${mission[@]}" --world "$w" --speeds 1.0 --seeds 10 --out "$out/catalogue/$w"
  done
}

speeds() {
  "$sweep" "${mission[@]}" --world straight --speeds 0.5,1.5,2.0 --seeds 10 --out "$out/speeds"
}

# Float-level: the evaluation set again with Embree's kernels capped at SSE4.2, so every depth
# ray's hit differs in its last bits (an outcome that flips here hinges on rounding).
# FLOAT_COUNT worlds (default all 300).
floatlevel() {
  TUNNELFLY_EMBREE_ISA=sse4.2 "$sweep" "${mission[@]}" --generate "${FLOAT_COUNT:-300}" \
    --gen-seed "$gen_seed" --speeds 1.0 --seeds 1 --out "$out/floatlevel_sse4.2"
}

# The first PERTURB_COUNT (30) worlds of the evaluation set again, each with one setting moved.
# The VIO flies them, so the sensors it reads are perturbed (IMU noise, a dimmer LED); the truth
# stand-in's pose noise (estimator.truth.*) moved nothing since the VIO became the default.
perturbation() {
  local -A variants=(
    [camera_noise_x1.5]="camera.depth.noise_sigma_1m=0.00375"
    [imu_noise_x2]="imu.accel_noise_density=0.0034 imu.gyro_noise_density=0.000488"
    [led_half]="camera.grey.led_intensity=50"
    [mapping_15hz]="mapping.rate_hz=15"
    [mapping_30hz]="mapping.rate_hz=30"
    [planner_seed_2]="planning.center_line.seed=2"
  )
  for name in "${!variants[@]}"; do
    local params=()
    for kv in ${variants[$name]}; do params+=(--param "$kv"); done
    "$sweep" "${mission[@]}" --generate "${PERTURB_COUNT:-30}" --gen-seed "$gen_seed" \
      --speeds 1.0 --seeds 1 "${params[@]}" --out "$out/perturbation/$name"
  done
}

for m in ${MATRICES:-generated fresh catalogue speeds perturbation floatlevel}; do
  echo "run-robustness: $m -> $out"
  "$m"
done
