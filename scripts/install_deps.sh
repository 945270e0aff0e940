#!/usr/bin/env bash
# Installs the Debian 12 packages opapack builds and tests with. Installs only what is missing,
# so it is quick on a machine that already has them. --browser adds Chromium, which the viewer's
# browser test drives (the test job passes it). wrk is the load generator of scripts/loadtest.sh.
# libgloo-dev has the headers of c10d's Gloo process group (distributed jobs, docs/scale.md).
# pybind11 builds the Python module, whose tests run with Debian's numpy and pytest.
set -euo pipefail

packages=(
  g++ cmake ninja-build ccache pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libassimp-dev libqhull-dev libfcl-dev
  libbullet-dev libbullet-extras-dev
  libopencv-dev
  wordnet-base wordnet-dev
  libcpp-httplib-dev libssl-dev wrk
  libtinygltf-dev libosmesa6-dev librsvg2-dev
  libtorch-dev libopenblas0-pthread libgloo-dev
  libopen3d-dev
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  nodejs
)
if [ "${1:-}" = "--browser" ]; then
  packages+=(chromium)
fi
# libFuzzer and the sanitizers' runtimes come with clang (scripts/fuzz.sh).
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm bundles three.js into the viewer at build time. Some nodejs builds carry npm themselves
# (and conflict with Debian's npm package), so look for the command.
command -v npm > /dev/null || missing+=(npm)
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
run_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
run_root apt-get update -qq
DEBIAN_FRONTEND=noninteractive run_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
