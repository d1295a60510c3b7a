#!/usr/bin/env bash
# Installs the Debian packages feedcov needs, only those that are missing.
# Usage: tools/deps.sh [--test|--tools]   (--test adds what the test suite and CI use;
# --tools what the comparison and benchmark scripts use: the image front end's, and
# tools/bench_fit.sh's numpy/scipy reference)
set -euo pipefail
pkgs=(build-essential cmake pkg-config libgsl-dev libcjson-dev libopencv-dev libopencv-contrib-dev libopencv-videoio-dev libjpeg-dev libpng-dev libtiff-dev
      zlib1g-dev libplplot-dev
      plplot-driver-cairo)
if [[ "${1:-}" == "--test" ]]; then
  pkgs+=(clang-format clang libclang-rt-14-dev chromium python3 python3-numpy python3-pil python3-skimage valgrind time)
fi
if [[ "${1:-}" == "--tools" ]]; then
  pkgs+=(python3 python3-numpy python3-scipy python3-pil python3-skimage bc time imagej xvfb xauth openjdk-17-jdk-headless)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "feedcov: installing ${missing[*]}" >&2
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
