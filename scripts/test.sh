#!/usr/bin/env bash
# The whole test suite, as CI runs it: dependencies, a Release build with warnings as errors and
# its tests, then the same tests under AddressSanitizer + UndefinedBehaviorSanitizer, then the
# fuzz target of the YAML loaders for a bounded time.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
# Each stage's header says how long the run has taken so far (CI's budget is 20 min on 2 cores).
stage() { echo "== $1 (at $((SECONDS / 60))m$((SECONDS % 60))s)"; }

stage "Release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCDPR_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

stage "Install, then build the examples against it with find_package(cdpr)"
prefix=$(mktemp -d)
cmake --install build --prefix "$prefix" >/dev/null
cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build build/examples -j "$jobs" >/dev/null
build/examples/01_inspect_pose robots/hephaestus_standin.yaml
build/examples/02_simulate_scenario scenarios/paper_disturbance.yaml smc
rm -rf "$prefix"

stage "Sanitizer build (ASan + UBSan) and tests"
# Portable code paths (no -march=native) at -O1 with line tables: what ASan recommends, and
# the build that also checks cdpr without AVX.
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCDPR_SANITIZE=ON -DCDPR_NATIVE=OFF -DCDPR_WARNINGS_AS_ERRORS=ON -DCDPR_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j "$jobs"
# MpcRealtime.* replay whole closed loops against the dense solver (≈ 150 s each under ASan):
# they check numbers, which the Release run above does; the sanitizer run keeps every other test.
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-sanitize --output-on-failure -j "$jobs" -LE slow -E '^MpcRealtime\.'

if [ -f scripts/fuzz.sh ]; then
  stage "Fuzzing the YAML loaders"
  bash scripts/fuzz.sh
fi
stage "done"
