#!/usr/bin/env bash
# Fuzzes the world YAML loader, the parameter YAML loader, the strict command-line number parser,
# the ground's WebSocket bytes, the map decoder and the vehicle's command handler
# (tests/fuzz, libFuzzer + ASan + UBSan):
# builds them with clang into build-fuzz, runs each for a bounded time over a working copy of the
# committed seeds (tests/fuzz/corpus/<target>), and reports executions and crashes per target.
# Crash inputs are kept in build-fuzz/fuzz/<target>/artifacts/. Exit status 1 if any target found one.
#   deploy/run-fuzz.sh [seconds per target, default 60]
# Needs clang and its runtime (Debian: clang, libclang-rt-dev; deploy/install-deps.sh with
# TUNNELFLY_FUZZ_DEPS=1). Never part of ctest.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="${FUZZ_BUILD_DIR:-$here/build-fuzz}"
jobs="${JOBS:-2}"

command -v clang++ >/dev/null || { echo "run-fuzz: clang++ not found (apt-get install clang)"; exit 2; }
mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DTUNNELFLY_FUZZ=ON \
  -DTUNNELFLY_BUILD_TESTS=OFF -DTUNNELFLY_BUILD_BENCH=OFF >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 2; }
# corpus folder (tests/fuzz/corpus/<name>) -> fuzz target
declare -A targets=([world]=fuzz_world_yaml [params]=fuzz_param_yaml [cli]=fuzz_cli_number
                    [ws_command]=fuzz_ws_command [map_decoder]=fuzz_map_decoder
                    [vehicle_commands]=fuzz_vehicle_commands)
cmake --build "$build" -j"$jobs" --target "${targets[@]}" || exit 2

status=0
summary=""
for target in world params cli ws_command map_decoder vehicle_commands; do
  bin="$build/tests/fuzz/${targets[$target]}"
  work="$build/fuzz/$target"
  mkdir -p "$work/corpus" "$work/artifacts"
  rm -f "$work/artifacts"/*
  # -rss_limit_mb: an input that needs more than 2 GB is a finding (the alias bomb took 1.9 GB);
  # -timeout: one input taking over 10 s is a finding (a hang).
  dict=()
  case "$target" in world | params) dict=(-dict="$here/tests/fuzz/yaml.dict") ;; esac
  "$bin" "$work/corpus" "$here/tests/fuzz/corpus/$target" "${dict[@]}" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" >"$work/fuzz.log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/fuzz.log" | grep -o '[0-9]*$')
  crashes=$(find "$work/artifacts" -type f | wc -l)
  line="$target: ${execs:-?} executions in ${seconds} s, $crashes crash/timeout/oom inputs, exit $rc"
  echo "run-fuzz: $line"
  summary+="$line"$'\n'
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    status=1
    grep -m1 -A20 'ERROR: \|==ERROR\|runtime error' "$work/fuzz.log"
  fi
done
printf '\nrun-fuzz summary (%s s per target):\n%s' "$seconds" "$summary"
exit $status
