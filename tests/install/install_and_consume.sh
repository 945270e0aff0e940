#!/bin/sh
# Installs a build tree into a temporary prefix, builds a project outside the tree against it
# with find_package(opapack), runs it with a heuristic and a learned method, then packs with the
# installed opapack from another folder and checks that no source-tree path is compiled in.
# Usage: install_and_consume.sh <build dir> <source dir>
set -eu
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
# A program of another project finds the installed models through $OPAPACK_MODELS.
OPAPACK_MODELS="$work/prefix/share/opapack/models" "$work/consumer/consumer" hm opa
cd "$work"
env -u OPAPACK_MODELS -u OPAPACK_DATA "$work/prefix/bin/opapack" pack --method opa --subset kitchen --sequence-length 30 \
  --seed 7 --out "$work/pack.json"
test -s "$work/pack.json"
if grep -a -q "$source" "$work/prefix/bin/opapack"; then
  echo "install_and_consume: the installed opapack holds the source path $source" >&2
  exit 1
fi
echo "install_and_consume: ok"
