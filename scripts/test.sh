#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite:
#  1. the Release build with every test (core, io, plot, CLI, packaging, the Python
#     module's pytest suite, python/tests, the replay page in headless Chromium, and a real
#     Slurm job array on a local single-node cluster, tests/slurm), via CTest;
#  2. every test again under AddressSanitizer + UndefinedBehaviorSanitizer (core, io, plot, eval,
#     OMPL, and the CLI tests, which then run the sanitized ofnav), except the training tests:
#     libtorch is not built with the sanitizers (docs/robustness.md#sanitizers);
#  3. the evaluation harness's thread-count determinism tests under ThreadSanitizer
#     (scripts/tsan.sh);
#  4. every libFuzzer harness for 20 s over its corpus (scripts/fuzz.sh 20).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${OFNAV_JOBS:-2}"

scripts/install-deps.sh

# ccache, when present, with paths taken relative to this clone: a fresh clone elsewhere hits
# the cache a previous clone filled.
# The sanitizer build has debug info: its paths are mapped to the clone's root, or ccache would
# hash the build folder's path into every entry.
launcher=()
asan_flags=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  asan_flags=("-DCMAKE_CXX_FLAGS=-fdebug-prefix-map=$PWD=.")
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
cmake --build build -j"$jobs"
# install-deps.sh installed pybind11, so a build without the Python module is a broken setup.
if ! compgen -G "build/python/ofnav/_core*.so" >/dev/null; then
  echo "test.sh: the Python module was not built (see 'ofnav:' lines of the cmake output)" >&2
  exit 1
fi
ctest --test-dir build --output-on-failure -j"$jobs"

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOFNAV_SANITIZE=ON \
  -DOFNAV_BUILD_APPS=ON -DOFNAV_WITH_TORCH=OFF -DOFNAV_WITH_PYTHON=OFF -DOFNAV_BUILD_BENCHMARKS=OFF \
  -DOFNAV_INSTALL=OFF \
  "${launcher[@]}" "${asan_flags[@]}"
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

scripts/tsan.sh

# A regression in a parser shows up here: every fuzz target, 20 s over its corpus.
scripts/fuzz.sh "${OFNAV_FUZZ_SECONDS:-20}"
