#!/usr/bin/env bash
# The main job, a demo: installs what is missing, builds, packs 100 seeded sequences of the
# built-in catalog with hm (the best-known heuristic), irbpp (the geometry-only learned policy)
# and opa (OPA-Net) in physics (Bullet: every placement settles, the metrics are taken on the
# settled scene), prints the metrics table and writes out/report.json; then packs one sequence
# with opa and writes the viewer page out/view.html, a rendering out/view.png and the scene
# out/scene.glb of the settled packing. Options go to the eval run, e.g. scripts/run_main.sh --sequences 200 --subset kitchen.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/opapack eval --subset all --methods hm,irbpp,opa --sequences 100 --seed 1 --physics bullet \
  --out out/report.json "$@"
./build/opapack pack --subset all --method opa --seed 1 --physics bullet --out out/pack_opa.json \
  --html out/view.html --png out/view.png --gltf out/scene.glb
