#!/bin/sh
# Configures opapack with every combination of OPAPACK_BUILD_TESTS, _BENCHMARKS, _VIEWER and
# _CLI (16 configures, a few seconds each), and checks that a build without the viewer never
# looks for npm.
# Usage: configure_every_combination.sh <source dir>
set -eu
source=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for tests in ON OFF; do
  for benchmarks in ON OFF; do
    for viewer in ON OFF; do
      for cli in ON OFF; do
        name="tests=$tests benchmarks=$benchmarks viewer=$viewer cli=$cli"
        dir="$work/$tests-$benchmarks-$viewer-$cli"
        if ! cmake -S "$source" -B "$dir" -G Ninja -DOPAPACK_BUILD_TESTS=$tests -DOPAPACK_BUILD_BENCHMARKS=$benchmarks \
          -DOPAPACK_BUILD_VIEWER=$viewer -DOPAPACK_BUILD_CLI=$cli > "$dir.log" 2>&1; then
          cat "$dir.log"
          echo "configure_every_combination: configure failed with $name" >&2
          exit 1
        fi
        if [ $viewer = OFF ] && grep -q "^NPM_PROGRAM" "$dir/CMakeCache.txt"; then
          echo "configure_every_combination: $name looked for npm" >&2
          exit 1
        fi
        rm -rf "$dir"
      done
    done
  done
done
echo "configure_every_combination: 16 of 16 configure"
