#!/bin/bash
# Builds the libFuzzer harnesses (fuzz/, clang-14, OFNAV_FUZZ=ON in build-fuzz/) and runs every
# target for SECONDS (default 600) over its checked-in corpus, with its dictionary,
# -rss_limit_mb=2048 and -timeout=10. Prints per target the executions, the coverage and the
# outcome; exits non-zero on any crash, leak, timeout or out-of-memory. SECONDS=0 only builds.
# usage: scripts/fuzz.sh [SECONDS]    FUZZ_JOBS: targets run at once (default: the cores)
# A finding's input is left in build-fuzz/artifacts/ (crash-*, leak-*, timeout-*, oom-*);
# replay it with build-fuzz/fuzz/fuzz_TARGET FILE. New inputs the fuzzer finds go to a scratch
# folder, not to fuzz/corpus/ (scripts/fuzz-corpus.sh rebuilds that).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
jobs=${FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache "-DCMAKE_CXX_FLAGS=-fdebug-prefix-map=$PWD=.")
fi
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DOFNAV_FUZZ=ON -DOFNAV_BUILD_TESTS=OFF -DOFNAV_BUILD_BENCHMARKS=OFF -DOFNAV_WITH_TORCH=OFF \
  -DOFNAV_WITH_OMPL=OFF -DOFNAV_INSTALL=OFF "${launcher[@]}" > build-fuzz.log 2>&1 ||
  { cat build-fuzz.log >&2; exit 1; }
cmake --build build-fuzz --target fuzzers -j"$jobs" >> build-fuzz.log 2>&1 ||
  { tail -50 build-fuzz.log >&2; exit 1; }
rm -f build-fuzz.log
[ "$seconds" -gt 0 ] || exit 0

targets=$(sed -n '/set(OFNAV_FUZZ_TARGETS/,/)/p' fuzz/CMakeLists.txt | tr -d '()' |
  sed 's/set//; s/OFNAV_FUZZ_TARGETS//' | tr -s ' \n' '\n' | grep -v '^$')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p build-fuzz/artifacts
run_one() {  # run_one TARGET: its log goes to $work/TARGET.log, its exit status to TARGET.rc
  local t=$1
  mkdir -p "$work/$t"
  set +e
  # libFuzzer writes new inputs to the first folder only: the scratch one.
  build-fuzz/fuzz/fuzz_"$t" "$work/$t" "fuzz/corpus/$t" -dict="fuzz/dict/$t.dict" \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/artifacts/$t-" > "$work/$t.log" 2>&1
  echo $? > "$work/$t.rc"
}
export -f run_one
export work seconds
echo "$targets" | xargs -P "$jobs" -I{} bash -c 'run_one {}'

status=0
printf '%-22s %12s %8s %8s  %s\n' target executions cov corpus result
for t in $targets; do
  log="$work/$t.log"
  rc=$(cat "$work/$t.rc" 2>/dev/null || echo "no status")
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)
  corp=$(grep -oE 'corp: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)
  result=clean
  if [ "$rc" != 0 ]; then
    status=1
    result="FAILED (exit $rc): $(grep -m1 -oE 'ERROR: [A-Za-z]+: [^ ]+( [^ ]+)?|ERROR: libFuzzer: [a-z-]+|deadly signal|uncaught exception' "$log" || echo see log)"
    cp "$log" "build-fuzz/artifacts/$t.log"
  fi
  printf '%-22s %12s %8s %8s  %s\n' "$t" "${execs:-?}" "${cov:-?}" "${corp:-?}" "$result"
done
[ $status = 0 ] || echo "fuzz: findings above; logs and inputs in build-fuzz/artifacts/" >&2
exit $status
