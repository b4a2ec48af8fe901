#!/usr/bin/env bash
# The README's test command: installs dependencies, builds everything, runs every ctest suite
# (unit + integration, including the multi-process and browser tests). Benchmarks are built, not run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/deploy/install-deps.sh"
bash "$here/deploy/build.sh"
build_dir="${BUILD_DIR:-$here/build}"
ctest --test-dir "$build_dir" --output-on-failure -j"${JOBS:-2}" "$@"
