#!/usr/bin/env bash
# Configures one clang build folder with AddressSanitizer + UndefinedBehaviorSanitizer in which
# both the tests and the libFuzzer targets of the YAML loaders are built: every cdpr layer also
# carries libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link), so the same objects
# serve the tests and the fuzzers. Portable code paths (no -march=native) at -O1 with line tables,
# as ASan recommends; closed loops of the tests shortened (CDPR_TEST_SHORT_LOOPS).
#   configure-sanitizer-tree.sh FOLDER [more CMake arguments, e.g. -DCDPR_BUILD_TESTS=OFF]
# Used by scripts/test.sh and scripts/fuzz.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1
shift
cxx=${FUZZ_CXX:-$(command -v clang++ || command -v clang++-14 || true)}
if [ -z "$cxx" ]; then
  echo "configure-sanitizer-tree.sh: clang++ not found (Debian: apt-get install clang libclang-rt-14-dev)" >&2
  exit 1
fi
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" "${launcher[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCDPR_SANITIZE=ON -DCDPR_BUILD_FUZZERS=ON -DCDPR_NATIVE=OFF -DCDPR_BUILD_BENCHMARKS=OFF \
  -DCDPR_TEST_SHORT_LOOPS=ON -DCDPR_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
