#!/usr/bin/env bash
# The whole test suite, as CI runs it: dependencies; a Release build (portable flags, warnings as
# errors) with every test and benchmark program, and its tests; installs of it as static and as
# shared libraries, each used through find_package(cdpr); one clang ASan + UBSan tree that builds
# the tests (run there with shortened closed loops) and the fuzz targets of the YAML loaders,
# which then fuzz for a bounded time. Every test program under tests/ is found by CMake and ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
# Each stage's header says how long the run has taken so far (CI's budget is 25 min on 2 cores).
stage() { echo "== $1 (at $((SECONDS / 60))m$((SECONDS % 60))s)"; }
# ccache: the shared-library tree below compiles exactly what the Release tree compiled. Paths are
# hashed relative to the clone (and not the build folder), so a clone elsewhere on a machine that
# has built cdpr before reuses that work; precompiled headers are cached too.
ccache=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
export CCACHE_SLOPPINESS="pch_defines,time_macros,include_file_mtime,include_file_ctime"

stage "Release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCDPR_WARNINGS_AS_ERRORS=ON "${ccache[@]}" \
  -DCDPR_BUILD_TESTS=ON -DCDPR_BUILD_BENCHMARKS=ON -DCDPR_NATIVE=OFF -DBUILD_SHARED_LIBS=OFF >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

stage "Install (static, then shared libraries); build and run the examples against each"
check_install() {  # $1: build folder; the examples are built against its install
  local prefix
  prefix=$(mktemp -d)
  cmake --install "$1" --prefix "$prefix" >/dev/null
  cmake -S examples -B "$1/examples" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
  cmake --build "$1/examples" -j "$jobs" >/dev/null
  "$1/examples/01_inspect_pose" robots/hephaestus_standin.yaml >/dev/null
  "$1/examples/02_simulate_scenario" scenarios/paper_disturbance.yaml smc
  "$1/examples/03_c_closed_loop" scenarios/paper_disturbance.yaml mpc  # C99 through libcdpr_c
  # The installed tool runs from the install alone (with shared layers: found through its RPATH).
  "$prefix/bin/cdpr" inspect robots/hephaestus_standin.yaml --pose 2 -1 4 0 0 0 >/dev/null
  rm -rf "$prefix"
}
check_install build
cmake -S . -B build-shared -DCMAKE_BUILD_TYPE=Release -DCDPR_WARNINGS_AS_ERRORS=ON "${ccache[@]}" \
  -DBUILD_SHARED_LIBS=ON -DCDPR_BUILD_TESTS=OFF -DCDPR_BUILD_BENCHMARKS=OFF -DCDPR_NATIVE=OFF >/dev/null
cmake --build build-shared -j "$jobs"
check_install build-shared

stage "Sanitizer tree (clang, ASan + UBSan): tests and fuzz targets"
bash scripts/configure-sanitizer-tree.sh build-sanitize
cmake --build build-sanitize -j "$jobs"
# Left to the Release run above, which checks their numbers: MpcRealtime.* replay whole closed
# loops against the dense solver (≈ 150 s each under ASan); the Python study tests (label slow)
# do not touch C++; and CLI tests that repeat, through the tool, code the sanitizer run covers
# elsewhere (50–80 s each under ASan): the campaign's shards, SIGKILL + --resume, a row against
# its single run and --jobs 1 (the thread pool (--jobs 2), mpirun and the results store keep
# their sanitized tests), the whole-run QP dump (the dump replay keeps its own) and the Python
# study reading the CLI's outputs. The sanitizer run keeps every other test, long loops shortened.
sanitizer_skips='^MpcRealtime\.|^CliCampaign\.(TwoShardsTogether|SigkillThenResume|ARowEqualsTheSingleRun|JobsOneGivesEveryRun)'
sanitizer_skips+='|^QpDump\.DumpedProblemsAreCanonical|^CliCompareEndToEnd\.ThePythonStudyReads'
# Also left to the Release run (60–150 s each under ASan, numbers checks of whole closed loops
# whose code the sanitized unit tests cover): the encoder loop against the pose loop, the C
# example's loop against `cdpr simulate` bit for bit (the C API keeps its sanitized CApi.* tests),
# the light robot's offset-free loop, and the CSV-quoting check of ladder.csv through Python.
sanitizer_skips+='|^EncoderSensing\.ClosedLoopOnEncoders|^Controllers/CExample\.'
sanitizer_skips+='|^ScaledDefaultsTest\.OffsetFreeMpcWithDefaultsTracksALightRobot|^cdpr_csv_quoting$'
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-sanitize --output-on-failure -j "$jobs" -LE slow -E "$sanitizer_skips"

stage "Fuzzing the YAML loaders (the sanitizer tree's fuzz targets)"
FUZZ_BUILD=build-sanitize bash scripts/fuzz.sh
stage "done"
