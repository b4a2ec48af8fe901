#!/usr/bin/env bash
# The README's main command: installs dependencies, builds, and flies the reference flight through
# the straight 0.6 m tunnel at 1.0 m/s, printing the JSON summary. Extra arguments go to the vehicle.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/deploy/install-deps.sh"
bash "$here/deploy/build.sh" >/dev/null
build_dir="${BUILD_DIR:-$here/build}"
exec "$build_dir/vehicle/app/tunnelfly-vehicle" --world straight --reference --speed 1.0 --seed 1 \
  --log-dir "${LOG_DIR:-$here/out/demo}" "$@"
