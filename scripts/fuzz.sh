#!/usr/bin/env bash
# Fuzzes the YAML loaders (robot and scenario files) with libFuzzer + ASan + UBSan for a bounded
# time and exits non-zero on any finding: a crash, a sanitizer report, a leak, an exception other
# than cdpr::InputError, a multi-line error message, a hang (> 5 s per input) or > 2 GB of memory.
#   FUZZ_SECONDS   total fuzzing time, shared by the targets (default 60; concurrent when there
#                  is a core per target)
#   FUZZ_BUILD     build folder (default build-fuzz; test.sh passes its sanitizer tree)
#   FUZZ_CXX       clang++ to use when the folder is configured here
# Findings are kept in $FUZZ_BUILD/findings/ (reproduce: $FUZZ_BUILD/fuzz/TARGET FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${FUZZ_BUILD:-build-fuzz}
total=${FUZZ_SECONDS:-60}
targets=(robot_file_fuzz scenario_file_fuzz)
per_target=$(( total / ${#targets[@]} ))
(( per_target >= 1 )) || per_target=1

# A folder configured with the fuzz targets (test.sh's sanitizer tree) is reused as it is;
# otherwise a sanitizer tree without tests is configured.
if ! grep -qs '^CDPR_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt"; then
  echo "== configure $build"
  bash scripts/configure-sanitizer-tree.sh "$build" -DCDPR_BUILD_TESTS=OFF -DCDPR_BUILD_APPS=OFF
fi
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"

findings="$build/findings"
mkdir -p "$findings"

# The targets run at once when there is a core for each (half the wall time), else in turn.
parallel=$(( $(nproc) >= ${#targets[@]} ? 1 : 0 ))

run_target() {
  local target=$1 corpus="$build/corpus/$1" log="$build/$1.log" seeds=() dir
  mkdir -p "$corpus"
  case $target in
    robot_file_fuzz) seeds=(fuzz/corpus/robot robots) ;;
    scenario_file_fuzz) seeds=(fuzz/corpus/scenario scenarios) ;;
  esac
  for dir in "${seeds[@]}"; do cp -f "$dir"/*.yaml "$corpus"/ 2>/dev/null || true; done
  echo "== $target: ${per_target} s on $(ls "$corpus" | wc -l) inputs"
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/fuzz/$target" "$corpus" -dict=fuzz/yaml.dict -max_total_time="$per_target" \
    -timeout=5 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    -artifact_prefix="$findings/$target-" >"$log" 2>&1
}

report() {
  local target=$1 rc=$2 log="$build/$1.log"
  echo "== $target"
  grep -E "^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)|^#[0-9]+.*DONE" \
    "$log" || true
  if [ "$rc" -ne 0 ]; then
    echo "fuzz.sh: $target found a problem (exit $rc); log: $root/$log" >&2
    grep -E "ERROR|SUMMARY|terminate|Test unit written" "$log" | head -20 >&2 || true
    return 1
  fi
}

# Start each target (in the background when they run at once), collect the exit codes, report.
pids=() codes=()
for i in "${!targets[@]}"; do
  run_target "${targets[$i]}" &
  pids[i]=$!
  if (( ! parallel )); then codes[i]=0; wait "${pids[i]}" || codes[i]=$?; fi
done
if (( parallel )); then
  for i in "${!targets[@]}"; do codes[i]=0; wait "${pids[i]}" || codes[i]=$?; done
fi
status=0
for i in "${!targets[@]}"; do report "${targets[$i]}" "${codes[i]}" || status=1; done
exit $status
