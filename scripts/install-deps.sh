#!/usr/bin/env bash
# Installs every Debian 12 package DIP Studio needs to build, test and run. Idempotent:
# packages that are already present are skipped by apt.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libtorch-dev libopenblas0-openmp   # without OpenBLAS LibTorch falls back to reference BLAS (~46x slower)
  libglfw3-dev libimgui-dev libglm-dev libepoxy-dev
  libembree-dev libtinygltf-dev libtinyobjloader-dev librecast-dev
  doctest-dev nlohmann-json3-dev libstb-dev libcli11-dev
  xvfb xauth
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
