#!/usr/bin/env bash
# ThreadSanitizer pass over the evaluation harness's thread-count determinism tests: builds
# ofnav_eval_tests with -fsanitize=thread in build-tsan/ and runs every Evaluation and Oracle
# test that runs episodes on TBB's threads (one and two threads compared), with
# halt_on_error=1: any data race fails. Under TSan the evaluation runs its tasks on std::threads
# rather than TBB's (Debian's libtbb is not instrumented; src/eval/evaluation.cpp, forEachIndex).
# Part of scripts/test.sh.
# usage: scripts/tsan.sh            (OFNAV_JOBS: build jobs, default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${OFNAV_JOBS:-2}"
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS=-fsanitize=thread -fdebug-prefix-map=$PWD=." \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread \
  -DOFNAV_WITH_TORCH=OFF -DOFNAV_WITH_PYTHON=OFF -DOFNAV_BUILD_BENCHMARKS=OFF \
  -DOFNAV_INSTALL=OFF "${launcher[@]}" \
  > build-tsan.log 2>&1 || { cat build-tsan.log >&2; exit 1; }
cmake --build build-tsan --target ofnav_eval_tests -j"$jobs" >> build-tsan.log 2>&1 ||
  { tail -50 build-tsan.log >&2; exit 1; }
rm -f build-tsan.log
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
  build-tsan/tests/ofnav_eval_tests \
  --gtest_filter='Evaluation.*Thread*:Oracle.IsDeterministicAtAnyThreadCount:Evaluation.AStopRequested*'
