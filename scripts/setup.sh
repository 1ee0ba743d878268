#!/usr/bin/env bash
# Installs what hevsim needs (Debian packages) and builds it.
#   scripts/setup.sh [BUILD_DIR] [extra cmake options...]
# Safe to run again: packages already present are not fetched, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config
          libfmt-dev nlohmann-json3-dev libeigen3-dev libtomlplusplus-dev libcli11-dev
          libgtest-dev libgmock-dev libbenchmark-dev libmatio-dev zlib1g-dev bc time
          chromium
          python3-dev pybind11-dev python3-pybind11 python3-numpy  # the Python module (cmake/python.cmake)
          python3-distributed python3-pytest python3-pandas        # its sweeps on Dask and its tests
          clang libclang-rt-14-dev)  # clang and libFuzzer for scripts/fuzz.sh
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm may come from elsewhere than Debian (NodeSource's nodejs bundles npm and
# conflicts with Debian's npm package): only fetched when no npm is on the path.
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The reports inline Plotly.js (one self-contained HTML file); the browser test drives Debian's
# chromium with playwright-core. Both come from npm into build/npm (ignored by git, never committed).
npm_dir=build/npm
if [ ! -f "$npm_dir/node_modules/plotly.js-dist-min/plotly.min.js" ] || [ ! -f "$npm_dir/node_modules/playwright-core/package.json" ]; then
  echo "setup: npm install plotly.js-dist-min playwright-core into $npm_dir" >&2
  mkdir -p "$npm_dir"
  npm install --no-save --no-audit --no-fund --prefix "$npm_dir" plotly.js-dist-min@4 playwright-core@1 >/dev/null
fi

build_dir=${1:-build}
shift || true
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"
