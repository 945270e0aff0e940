#!/usr/bin/env bash
# Configures and builds opapack in build/ (Release, Ninja, ccache). Extra arguments go to CMake.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh ${OPAPACK_INSTALL_FLAGS:-}
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# The same objects from any clone: ccache keys on paths below the base folder relatively.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j "$(nproc)"
