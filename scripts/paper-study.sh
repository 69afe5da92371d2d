#!/usr/bin/env bash
# The paper's disturbance-rejection study (Section 4) from a fresh machine: installs what it needs,
# builds the `cdpr` tool and the Python module (no tests, no benchmarks), runs every controller on the paper
# scenario and on the scenario where the limits bind, and writes the reports under results/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD_TARGETS=cdpr_cli bash scripts/build.sh
# The Python module too, when the build has it (pybind11-dev found), so that `import cdpr` works
# from build/python afterwards as the README says.
if cmake --build build --target help | grep -qw cdpr_python; then
  cmake --build build -j "$(nproc)" --target cdpr_python
fi
for scenario in paper_disturbance paper_disturbance_strong; do
  [ -f "scenarios/$scenario.yaml" ] || continue
  build/bin/cdpr compare "scenarios/$scenario.yaml" --out "results/$scenario"
done
