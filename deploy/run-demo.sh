#!/usr/bin/env bash
# The README's main command: installs dependencies, builds, then starts the ground station and the
# vehicle (simulated airframe, real-time mode) as two processes on this machine, prints the dashboard
# URL and waits: the vehicle localises the entrance and holds until the operator confirms it in the
# browser. Ctrl-C stops both.
#   WORLD=curved_2 SPEED=1.2 HTTP=127.0.0.1:8080 bash deploy/run-demo.sh
#   MODE=reference bash deploy/run-demo.sh      # the reference flight only, no ground station
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
world="${WORLD:-straight}"
speed="${SPEED:-1.0}"
http="${HTTP:-127.0.0.1:8080}"
log_dir="${LOG_DIR:-$here/out/demo}"

bash "$here/deploy/install-deps.sh"
bash "$here/deploy/build.sh" >/dev/null
mkdir -p "$log_dir"
vehicle="$build_dir/vehicle/app/tunnelfly-vehicle"

if [ "${MODE:-demo}" = "reference" ]; then
  exec "$vehicle" --world "$world" --reference --speed "$speed" --seed 1 --log-dir "$log_dir" --no-dds
fi

# Secure DDS on loopback by default (deploy/cyclonedds/secure.xml with the identities the build made
# in $build_dir/dds-security); CYCLONEDDS_URI=file://$here/deploy/cyclonedds/loopback.xml runs
# without security, for debugging, and both processes say so loudly.
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$here/deploy/cyclonedds/loopback.xml,file://$here/deploy/cyclonedds/secure.xml}"
export TUNNELFLY_DDS_SECURITY_DIR="${TUNNELFLY_DDS_SECURITY_DIR:-$build_dir/dds-security}"
"$build_dir/ground/tunnelfly-ground" --http "$http" --web-root "$build_dir/web/www" \
  > "$log_dir/ground.out" 2> "$log_dir/ground.log" &
ground_pid=$!
trap 'kill $ground_pid 2>/dev/null || true' EXIT INT TERM
for _ in $(seq 50); do
  grep -q "dashboard http" "$log_dir/ground.out" 2>/dev/null && break
  sleep 0.1
done
url=$(grep -o "http://[^ ]*" "$log_dir/ground.out" | head -1)
echo "================================================================"
echo " tunnelfly demo: open the dashboard in a browser on this machine:"
echo "   $url"
echo " The vehicle localises the tunnel entrance and waits for you to"
echo " confirm it (Confirm entrance: arm, then confirm) and set the speed."
echo "================================================================"
"$vehicle" --world "$world" --speed "$speed" --seed 1 --realtime --log-dir "$log_dir" \
  --param run.mission_time_limit_s=3600
