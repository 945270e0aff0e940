#!/usr/bin/env bash
# Installs the Debian 12 packages opapack builds and tests with. Installs only what is missing,
# so it is quick on a machine that already has them.
set -euo pipefail

packages=(
  g++ cmake ninja-build ccache pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libassimp-dev libqhull-dev libfcl-dev
  libbullet-dev libbullet-extras-dev
  libopencv-dev
  wordnet-base wordnet-dev
  libcpp-httplib-dev libssl-dev
  libtorch-dev libopenblas0-pthread
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
run_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
run_root apt-get update -qq
DEBIAN_FRONTEND=noninteractive run_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
