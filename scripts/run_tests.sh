#!/usr/bin/env bash
# The test job: installs what is missing, builds with warnings as errors, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
OPAPACK_INSTALL_FLAGS=--browser bash scripts/build.sh -DOPAPACK_WERROR=ON -DOPAPACK_BUILD_TESTS=ON -DOPAPACK_BUILD_BENCHMARKS=ON
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 900
