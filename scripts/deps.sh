#!/usr/bin/env bash
# Install the Debian 12 packages libcov builds and tests with (as root).
# Skips apt entirely when everything is already installed.
set -euo pipefail
PKGS=(
  cmake ninja-build g++ gcc make
  liblcm-dev liblcm-bin
  libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libgeographiclib-dev
  libtomlplusplus-dev
  libgdal-dev gdal-bin
  zlib1g-dev libzstd-dev liblz4-dev pkg-config
  libgtest-dev libbenchmark-dev
  python3
  clang-format pmccabe
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
