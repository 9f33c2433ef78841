#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite:
#  1. the Release build with every test (core, io, plot, CLI, packaging), via CTest;
#  2. the core tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${OFNAV_JOBS:-2}"

scripts/install-deps.sh

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOFNAV_SANITIZE=ON \
  -DOFNAV_BUILD_APPS=OFF -DOFNAV_BUILD_BENCHMARKS=OFF -DOFNAV_INSTALL=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"
