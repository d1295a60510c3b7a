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
  pkgs+=(clang-format clang libclang-rt-14-dev chromium python3 python3-numpy python3-pil python3-skimage
        valgrind time emscripten nodejs dpkg-dev) # emscripten: report.html's review, the predictor in WebAssembly
  command -v npm >/dev/null || pkgs+=(npm) # (nodesource's nodejs has its own npm)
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

# --test: report.html's review runs feedcov's predictor compiled to WebAssembly (src/wasm),
# which needs the few GSL files it calls compiled by emscripten too: GSL's Debian source of
# the installed version, unpacked under /usr/local/src/feedcov (CMake finds it there), and
# the browser test's puppeteer-core (tests/browser, from its package-lock.json).
fetch_gsl_source() {
  local dest=${FC_GSL_SOURCE_PARENT:-/usr/local/src/feedcov} ver tmp  # (CMake looks there)
  compgen -G "$dest/gsl-*/roots/brent.c" >/dev/null && return 0
  ver=$(dpkg-query -W -f='${Version}' libgsl-dev)
  tmp=$(mktemp -d)
  mkdir -p "$tmp/parts" "$tmp/lists/partial"
  # deb-src entries beside the system's deb ones, in a private apt configuration
  for f in /etc/apt/sources.list.d/*.sources; do
    if [[ -e $f ]]; then sed 's/^Types:.*/Types: deb-src/' "$f" >"$tmp/parts/$(basename "$f")"; fi
  done
  touch "$tmp/src.list"
  if [[ -e /etc/apt/sources.list ]]; then
    sed -n 's/^deb /deb-src /p' /etc/apt/sources.list >"$tmp/src.list"
  fi
  local apt=(apt-get -q -o Dir::Etc::SourceList="$tmp/src.list" -o Dir::Etc::SourceParts="$tmp/parts"
    -o Dir::State::Lists="$tmp/lists")
  echo "feedcov: fetching GSL's source ($ver) into $dest" >&2
  $SUDO mkdir -p "$dest"
  "${apt[@]}" update >&2
  (cd "$dest" && $SUDO "${apt[@]}" source "gsl=$ver" >&2)
  rm -rf "$tmp"
}
if [[ "${1:-}" == "--test" ]]; then
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO=sudo
  fetch_gsl_source
  here=$(cd "$(dirname "$0")/.." && pwd)
  [[ -d "$here/tests/browser/node_modules/puppeteer-core" ]] ||
    (cd "$here/tests/browser" && npm ci --no-audit --no-fund >&2)
fi
