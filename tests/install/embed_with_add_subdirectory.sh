#!/bin/sh
# Builds tests/install/embed, which embeds opapack with add_subdirectory, and runs it; checks that
# opapack left the embedding project's build type alone, and that -DOPAPACK_BUILD_VIEWER=OFF
# configures and builds viz without looking for npm.
# Usage: embed_with_add_subdirectory.sh <source dir>
set -eu
source=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S "$source/tests/install/embed" -B "$work/build" -G Ninja -DOPAPACK_SOURCE="$source" \
  -DCMAKE_CXX_FLAGS=-O2 -DOPAPACK_BUILD_VIEWER=OFF -DOPAPACK_BUILD_CLI=OFF > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
if grep -q "^CMAKE_BUILD_TYPE:STRING=." "$work/build/CMakeCache.txt"; then
  echo "embed_with_add_subdirectory: opapack set the embedding project's build type" >&2
  exit 1
fi
if grep -q "^NPM_PROGRAM" "$work/build/CMakeCache.txt"; then
  echo "embed_with_add_subdirectory: configure looked for npm with OPAPACK_BUILD_VIEWER=OFF" >&2
  exit 1
fi
cmake --build "$work/build" --target embedder > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/embedder" | tee "$work/out.txt"
grep -q "1234 built-in objects" "$work/out.txt"
grep -q "^viewer: left out (this opapack was built with -DOPAPACK_BUILD_VIEWER=OFF" "$work/out.txt"
echo "embed_with_add_subdirectory: ok"
