#!/usr/bin/env bash
# Builds opapack and its tests with ASan and UBSan in build-sanitize/ and runs the tests that
# exercise input handling, files, geometry, single packings, physics, inference and the CLI's
# bad-input battery. Left out, because their code runs in the tests that remain and
# instrumentation makes each of them take minutes: trainings, brute-force references and
# property tests over many random scenes, whole evaluations and reports, a distributed eval with
# a killed rank (its 60 s bound is for an uninstrumented build; the collectives and the join
# timeout run in the learning tests), the YCB imports, the install and embedding tests (they rebuild the project uninstrumented), repeated cell runs, the
# candidate cache's comparison with fresh traces over random episodes (the environment tests
# run the cache on boxes) and the offset maps' (168 s instrumented; the environment and
# observation tests run the maps), the
# service's pack-equivalence tests (each builds models of the whole catalog), and the browser test
# (chromium is not ours). Any sanitizer report fails its test.
# Usage: scripts/sanitize_tests.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# The same objects from any clone: ccache keys on paths below the base folder relatively.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DOPAPACK_SANITIZE=ON -DOPAPACK_WERROR=ON -DOPAPACK_BUILD_TESTS=ON -DOPAPACK_BUILD_BENCHMARKS=OFF -DOPAPACK_BUILD_PYTHON=OFF > build-sanitize.log 2>&1 ||
  { cat build-sanitize.log; exit 1; }
cmake --build build-sanitize -j "$(nproc)"
# Third-party libraries keep some allocations until exit: fuzz/lsan.supp names them.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
cd build-sanitize
left_out='^(Install\.|Browser\.|Training\.|Cli\.Training|All/HeuristicReference\.|HardSafety\.|Boxes\.|Metrics\.ClosePairsMatchBruteForce|Offsets\.MatchBruteForce|Candidates\.AreValid|CandidateCache\.|BufferOffsetMaps\.|Heuristics\.FollowHeightmapsThatDrop|Builtin\.EveryObjectFits|Ycb\.|Cli\.Ycb|Evaluation\.|Report\.|SettleModes/|Pack\.SameSeed|Cli\.PackTwice|Cli\.PhysicsMode|Cli\.EvalWrites|Cli\.DistributedEval|Cli\.HelpAndVersion|CellPipeline\.TheSameSeed|CellRun\.Frames|Service\.ADecisionIsThePacksNextPlacement|Service\.TheSameRequestGetsTheSameDecision)'
ctest --output-on-failure -j "$(nproc)" --timeout 900 -E "$left_out" "$@"
