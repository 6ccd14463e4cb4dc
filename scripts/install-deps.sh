#!/usr/bin/env bash
# Installs the Debian packages inkmat needs to build, test, fuzz (clang and its libFuzzer
# runtime, libclang-rt-14-dev) and benchmark (chromium: the
# gallery's browser test opens its pages headless); the Python module's (pybind11, NumPy;
# pytest, Matplotlib and OpenImageIO's Python module for its tests and example) and the Debian
# package's (dpkg-dev: dpkg-shlibdeps). Idempotent: only
# missing packages are installed. Needs root (or sudo) on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang libclang-rt-14-dev
  nlohmann-json3-dev libcli11-dev
  libopencv-core-dev libopencv-imgproc-dev
  libopenimageio-dev
  libembree-dev libassimp-dev assimp-testmodels
  libtbb-dev libfftw3-dev libxxhash-dev libcairo2-dev fonts-dejavu-core
  libplplot-dev plplot-driver-cairo
  libgtest-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-openimageio
  dpkg-dev libssl-dev parallel
  chromium time
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
