#!/usr/bin/env bash
# Configures and builds cdpr in build/ (Release, portable flags). Extra arguments go to CMake.
#   BUILD_TARGETS   only these targets, e.g. BUILD_TARGETS=cdpr_cli (default: everything,
#                   tests and benchmarks included)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for target in ${BUILD_TARGETS:-}; do targets+=(--target "$target"); done
cmake --build build -j "$(nproc)" "${targets[@]}"
