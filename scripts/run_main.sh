#!/usr/bin/env bash
# The main job: installs what is missing, builds, and evaluates the four heuristics on seeded
# sequences of the built-in objects, printing the metrics table and writing out/report.json.
# Pass options to override, e.g. scripts/run_main.sh --sequences 200 --subset kitchen.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/opapack eval --subset all --methods firstfit,dbl,minz,hm --sequences 50 --seed 1 --physics none \
  --out out/report.json "$@"
