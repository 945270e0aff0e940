#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build-fuzz/, and runs each
# for SECONDS seconds (default 30) from its seed corpus in fuzz/corpus/<target>/. New inputs go
# to build-fuzz/corpus/<target>/, findings to build-fuzz/findings/<target>/; the script fails on
# the first finding. Usage: scripts/fuzz.sh [SECONDS] [target ...]
# FUZZ_SEED (default 1) fixes libFuzzer's generator, so that CI explores the same inputs from run
# to run and a finding there is reproducible; give FUZZ_SEED=0 (a random seed) for longer hunts.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(csv catalog rules mesh vlm_answer orientation_cache model_metadata)
command -v clang++ > /dev/null || bash scripts/install_deps.sh --fuzz
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# The same objects from any clone: ccache keys on paths below the base folder relatively.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOPAPACK_FUZZ=ON \
  -DOPAPACK_BUILD_TESTS=OFF -DOPAPACK_BUILD_BENCHMARKS=OFF -DOPAPACK_BUILD_CLI=OFF -DOPAPACK_BUILD_VIEWER=OFF -DOPAPACK_BUILD_PYTHON=OFF > build-fuzz.log
cmake --build build-fuzz --target "${targets[@]/#/fuzz_}" >> build-fuzz.log
for target in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$target" "build-fuzz/findings/$target"
  echo "fuzz_$target: ${seconds} s"
  # UBSan reports abort, so that libFuzzer keeps the input that caused them.
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=fuzz/lsan.supp \
    "build-fuzz/fuzz/fuzz_$target" -max_total_time="$seconds" -seed="${FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="build-fuzz/findings/$target/" "build-fuzz/corpus/$target" "fuzz/corpus/$target" 2> "build-fuzz/fuzz_$target.log" ||
    { tail -40 "build-fuzz/fuzz_$target.log"; echo "fuzz_$target: finding in build-fuzz/findings/$target/" >&2; exit 1; }
  grep -E "^#[0-9]+.*(DONE|pulse)" "build-fuzz/fuzz_$target.log" | tail -1
done
