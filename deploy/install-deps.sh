#!/usr/bin/env bash
# Installs every Debian package tunnelfly builds, tests or runs with. Idempotent and non-interactive:
# packages already present are skipped by apt. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config ccache git python3
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libzstd-dev zlib1g-dev libspdlog-dev libfmt-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liboctomap-dev libdynamicedt3d-dev libpcl-dev libceres-dev
  libopencv-dev libopencv-contrib-dev libembree-dev
  cyclonedds-dev cyclonedds-tools openssl
  libcivetweb-dev civetweb
  chromium
)

# Optional: clang and its sanitizer/libFuzzer runtime for deploy/run-fuzz.sh (not needed to build
# or test tunnelfly): TUNNELFLY_FUZZ_DEPS=1 deploy/install-deps.sh
if [ "${TUNNELFLY_FUZZ_DEPS:-0}" = 1 ]; then PACKAGES+=(clang libclang-rt-dev); fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# Node.js and npm (for the dashboard's vendored three.js and the browser tests) usually come with the
# machine image; take Debian's only where none is on PATH, because Debian's npm conflicts with it.
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
