#!/usr/bin/env bash
# Installs every Debian package that Obscura's build, tests and demo need. Idempotent and
# non-interactive; runs apt-get only when something is missing.
set -euo pipefail
PACKAGES=(
  build-essential cmake ccache pkg-config
  libopenvdb-dev libboost-iostreams-dev liboctomap-dev libeigen3-dev libopencv-dev libtbb-dev
  libceres-dev libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libspdlog-dev
  clang-14 libclang-rt-14-dev  # the libFuzzer targets (tools/fuzz.sh, docs/robustness.md)
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
