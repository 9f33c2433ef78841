#!/usr/bin/env bash
# Installs every Debian 12 package ofnav needs to build, test and benchmark.
# Idempotent: only packages that are not yet installed are passed to apt-get.
set -euo pipefail

packages=(
  # toolchain; ccache keeps a fresh clone's rebuild cheap (scripts/test.sh uses it when present)
  build-essential cmake pkg-config git ccache
  # core
  libeigen3-dev
  # formats and output adapters
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libcairo2-dev libstb-dev libfmt-dev
  # runtime: parallel evaluation runs
  libtbb-dev
  # training only (ofnav train; inference does not need it): libtorch and its BLAS, and
  # Debian's Python torch to check that the saved state dict loads in Python
  libtorch-dev libopenblas0-pthread python3-torch
  # the rrt-star planner (ofnav::ompl, optional: OFNAV_WITH_OMPL): OMPL 1.5 and the Boost
  # libraries its CMake config links
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev libboost-graph-dev
  # fonts for figures (cairo toy text API falls back to DejaVu)
  fonts-dejavu-core
  # the libFuzzer harnesses (scripts/fuzz.sh, fuzz/): clang with its fuzzer and sanitizer
  # runtimes
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
  # the Python module (python/, OFNAV_WITH_PYTHON): pybind11 and Debian's Python headers;
  # NumPy at run time; pytest for python/tests; matplotlib for the examples; mypy's stubgen
  # for the type stubs of ofnav._core (a test checks they are current)
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib mypy
  # the replay page's browser tests (web/tests): Debian's chromium, headless, driven by
  # chromium-driver through selenium (nothing downloads a browser)
  chromium chromium-driver python3-selenium
  # sharded studies on Slurm (scripts/slurm/): the single-node local cluster that the CTest
  # slurm.array runs a real job array on (slurmctld, slurmd, the client commands, munge)
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
