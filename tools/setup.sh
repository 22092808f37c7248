#!/usr/bin/env bash
# Installs every Debian package that Obscura's build, tests and demo need. Idempotent and
# non-interactive; runs apt-get only when something is missing.
set -euo pipefail
PACKAGES=(
  build-essential cmake ccache pkg-config
  libopenvdb-dev libboost-iostreams-dev liboctomap-dev libeigen3-dev libopencv-dev libtbb-dev
  libceres-dev libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libspdlog-dev
  nodejs chromium
  openmpi-bin libopenmpi-dev
  clang-14 libclang-rt-14-dev  # the libFuzzer targets (tools/fuzz.sh, docs/robustness.md)
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Debian's nodejs comes without npm; NodeSource's nodejs ships it.
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# npm packages of the report's 3D view and its browser test (tools/report3d/package.json, pinned
# by package-lock.json): three.js and esbuild (bundled at build time, cmake/ReportAssets.cmake) and
# playwright-core (drives Debian's chromium in the report_browser test). Installed once.
report3d="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/report3d"
if [ ! -f "$report3d/node_modules/three/package.json" ] || [ ! -x "$report3d/node_modules/.bin/esbuild" ] ||
   [ ! -f "$report3d/node_modules/playwright-core/package.json" ]; then
  echo "setup: npm ci in $report3d"
  (cd "$report3d" && npm ci --no-audit --no-fund --loglevel=error)
else
  echo "setup: npm packages of tools/report3d present"
fi
