#!/bin/sh
# `pip install .` works offline: installs the package into a temporary folder with the
# interpreter's pip, reusing the build folder (OPAPACK_BUILD_DIR), and packs with the installed
# copy alone, its models found inside the package. Exit 77 (skipped) when python3 has no pip.
# Usage: pip_install.sh <source dir> <build dir>
set -eu
source=$1
build=$2
python3 -m pip --version > /dev/null 2>&1 || { echo "pip_install: python3 has no pip; skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
OPAPACK_BUILD_DIR="$build" python3 -m pip install --no-deps --disable-pip-version-check --target "$work/site" "$source" > "$work/pip.log" 2>&1 ||
  { cat "$work/pip.log"; echo "pip_install: pip install failed" >&2; exit 1; }
cd "$work"
env -u OPAPACK_MODELS -u OPAPACK_DATA PYTHONPATH="$work/site" PYTHONDONTWRITEBYTECODE=1 python3 - "$work/site" <<'PY'
import os, sys
import opapack
site = sys.argv[1]
assert opapack.__file__.startswith(site), opapack.__file__
result = opapack.pack("opa", subset="kitchen", seed=2, sequence_length=20)   # the model comes from the wheel
assert result["method"] == "opa" and result["placements"], result.keys()
assert opapack.recognize("ceramic mug")["properties"]["fragile"]           # the labelled examples too
print("pip_install: installed in", site, "- opa packed", len(result["placements"]), "objects")
PY
