#!/usr/bin/env bash
# Installs the Debian packages cellplan needs (only those missing) and builds it
# (Release) in build/. Sourced by run.sh and test.sh; safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev
  libyaml-cpp-dev
  liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev libtinyxml-dev
  libfcl-dev libccd-dev libqhull-dev
  libassimp-dev
  libompl-dev libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  libginac-dev
  liborocos-kdl-dev
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libjs-three chromium eslint tidy
  clang libclang-rt-14-dev
  slurm-wlm munge python3
  python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Node.js for the xacro expander (scripts/xacro: the npm package xacro-parser, which
# Debian does not package); Debian's nodejs and npm where the machine has no node.
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  echo "setup: installing nodejs npm"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
# The lock file pins every package; installed again only when it changed.
if [ ! -f scripts/xacro/node_modules/.package-lock.json ] ||
  [ scripts/xacro/package-lock.json -nt scripts/xacro/node_modules/.package-lock.json ]; then
  echo "setup: npm ci in scripts/xacro"
  npm ci --prefix scripts/xacro --no-audit --no-fund --loglevel=error
fi

BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j "$(nproc)"
