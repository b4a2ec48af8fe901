#!/usr/bin/env bash
# Sanitizer runs (docs/security.md, section 4): the unit tests under ASan + UBSan, the threaded code (the mapping
# pipeline's worker, the ground station's web/DDS/push threads) under TSan. 0 findings is the bar:
# any report fails its test (abort/halt on error) and this script exits 1.
#   deploy/run-sanitizers.sh [asan|tsan|all]        (default all)
# Build dirs: ${SAN_BUILD_ROOT:-repo root}/build-asan, build-tsan (RelWithDebInfo, ccache, -j${JOBS:-2}).
# SAN_FILTER=regex restricts the ASan run to the unit test targets it matches (e.g.
# 'common|mission|planning|estimation|sim_world|ground' for the pure-logic modules).
# Suppressions (deploy/sanitizers/*.supp) are for findings inside uninstrumented system libraries
# only, each with its reason; a finding in our code is fixed, never suppressed.
# Never part of ctest or CI: an ASan build of every unit test takes 30+ min on 2 cores.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
root="${SAN_BUILD_ROOT:-$here}"
jobs="${JOBS:-2}"
what="${1:-all}"
supp="$here/deploy/sanitizers"
export CCACHE_BASEDIR="$here"

# The TSan run: the mapping worker thread and the ground's threads (unit + the ground-only
# integration test, which starts tunnelfly-ground's Civetweb, DDS and push threads).
tsan_tests=(mapping_pipeline_test ground_unit ground_station_integration)

configure() {  # dir sanitize-list
  mkdir -p "$1"
  cmake -S "$here" -B "$1" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUNNELFLY_SANITIZE="$2" \
    -DTUNNELFLY_BUILD_BENCH=OFF >"$1/configure.log" 2>&1 || { cat "$1/configure.log"; return 2; }
}

# Unit test targets: the build targets whose name is a ctest name of label unit, or its prefix
# before a shard suffix (<target>_<shard>), filtered by SAN_FILTER.
unit_targets() {
  local tests; tests="$(ctest --test-dir "$1" -L unit -N | sed -n 's/^ *Test *#[0-9]*: //p')"
  cmake --build "$1" --target help | sed -n 's/^\.\.\. //p' | TESTS="$tests" python3 -c '
import os, re, sys
tests = os.environ["TESTS"].split()
flt = re.compile(os.environ.get("SAN_FILTER", ""))
for t in sorted(set(sys.stdin.read().split())):
    if flt.search(t) and any(n == t or n.startswith(t + "_") for n in tests):
        print(t)'
}

run_ctest() {  # dir label-args... ; output into dir/sanitizer-ctest.log
  local dir="$1"; shift
  ctest --test-dir "$dir" --output-on-failure --timeout 3600 "$@" 2>&1 | tee "$dir/sanitizer-ctest.log"
  return "${PIPESTATUS[0]}"
}

findings() {  # dir: count of sanitizer reports in the ctest log
  grep -cE '^(==[0-9]+==ERROR: |WARNING: ThreadSanitizer|SUMMARY: (Address|Undefined|Thread)Sanitizer)|runtime error: ' \
    "$1/sanitizer-ctest.log" || true
}

run_asan() {
  local dir="$root/build-asan"
  configure "$dir" address,undefined || return 2
  mapfile -t targets < <(unit_targets "$dir")
  [ "${#targets[@]}" -gt 0 ] || { echo "run-sanitizers: no unit targets match '${SAN_FILTER:-}'"; return 2; }
  echo "run-sanitizers: asan: building ${#targets[@]} unit test targets: ${targets[*]}"
  cmake --build "$dir" -j"$jobs" --target "${targets[@]}" || return 2
  local regex; regex="^($(IFS='|'; echo "${targets[*]}"))(_.*)?$"
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:suppressions=$supp/asan.supp" \
  LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp" \
    run_ctest "$dir" -L unit -R "$regex"
  local rc=$?
  echo "run-sanitizers: asan+ubsan: ctest exit $rc, $(findings "$dir") sanitizer report lines"
  return $rc
}

run_tsan() {
  local dir="$root/build-tsan"
  configure "$dir" thread || return 2
  echo "run-sanitizers: tsan: building ${tsan_tests[*]}"
  cmake --build "$dir" -j"$jobs" --target "${tsan_tests[@]}" || return 2
  local regex; regex="^($(IFS='|'; echo "${tsan_tests[*]}"))(_.*)?$"
  # (If TSan aborts with "unexpected memory mapping" on a kernel with vm.mmap_rnd_bits > 28, run
  # this script under `setarch "$(uname -m)" -R`.)
  # TSan slows everything ~10x: the integration test's wall-clock bounds scale with it
  # (tests/integration/ground_test_support.h, timing_scale); ctest and CI run them at 1.
  TUNNELFLY_TIMING_SCALE=10 \
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp" \
    run_ctest "$dir" -R "$regex"
  local rc=$?
  echo "run-sanitizers: tsan: ctest exit $rc, $(findings "$dir") sanitizer report lines"
  return $rc
}

status=0
case "$what" in
  asan) run_asan || status=1 ;;
  tsan) run_tsan || status=1 ;;
  all) run_asan || status=1; run_tsan || status=1 ;;
  *) echo "usage: $0 [asan|tsan|all]"; exit 2 ;;
esac
exit $status
