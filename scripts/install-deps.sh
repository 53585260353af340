#!/usr/bin/env bash
# Installs every Debian 12 package fsw needs to build, test and benchmark.
# Idempotent: packages already present are left alone; apt-get update runs only when
# something is missing. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates
  zlib1g-dev libfftw3-dev libopenimageio-dev openimageio-tools libimath-dev
  libnifti2-dev libteem-dev libvolpack1-dev libgdcm-dev
  libcli11-dev nlohmann-json3-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  ocl-icd-opencl-dev opencl-c-headers opencl-clhpp-headers pocl-opencl-icd clinfo
  libclfft-dev
  python3-matplotlib pybind11-dev python3-pytest python3-openimageio
  libboost-dev libturbojpeg0-dev libpng-dev
  chromium
  clang-14 libclang-rt-14-dev   # scripts/fuzz.sh: libFuzzer and the sanitizers' runtimes
  openmpi-bin libopenmpi-dev python3-mpi4py  # fsw-mpi, python/examples/mpi_bricks.py, label mpi
)
# The browser test's driver (puppeteer-core, tests/browser/package-lock.json) runs on Node.js:
# Debian's nodejs and npm unless a node is already installed (e.g. NodeSource's, with its own
# npm, which Debian's npm package would conflict with).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
