#!/usr/bin/env bash
# Installs everything cdpr needs to build, test and draw its figures: Debian packages only.
# Used by the README and by .ci/run. Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  ccache                         # CI: the shared-library tree reuses the Release tree's objects
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libtinyxml2-dev                # `cdpr import caspr` reads CASPR XML models
  libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev            # independent QP solver, for the cross-check tests only
  clang libclang-rt-14-dev       # libFuzzer target of the YAML loaders
  python3 python3-matplotlib python3-numpy   # figures of `cdpr compare`
  libjs-three                    # three.js, inlined into replay.html at build time
  chromium nodejs                # the replay page's test in a headless browser
  openmpi-bin libopenmpi-dev     # `cdpr campaign` under mpirun/srun (the MPI driver is optional)
  pybind11-dev python3-dev python3-pytest python3-yaml  # the Python module `cdpr`, its tests
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
