#!/usr/bin/env bash
# The test suite: set up (Debian packages, Release build), run every test with ctest,
# then the same suite built Debug (asserts on) with AddressSanitizer and
# UndefinedBehaviorSanitizer, then the fuzz harnesses for a short run. CELLPLAN_QUICK=1
# runs the Release suite only (for a quick local check; CI runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."
# Each phase's wall time, printed as it ends (the CI log shows where the minutes go).
t_phase=$(date +%s)
phase() { local now; now=$(date +%s); echo "test.sh: $1: $((now - t_phase)) s"; t_phase=$now; }
scripts/setup.sh
phase "set-up and Release build"
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
phase "Release suite"
if [ "${CELLPLAN_QUICK:-0}" = 1 ]; then exit 0; fi

# Sanitizers: the library, the CLI and the tests, asserts on, built with clang, which also
# builds the fuzz harnesses in the same tree (coverage only in the loaders; one build
# instead of two). Line tables only: ASan's reports name file and line, and the 35 test
# programs link several times faster than with full debug information. The soaks run
# shorter there (the Release run above does their full counts). Suppressions: third-party
# leaks only (tests/sanitizer/lsan.supp says why).
ASAN_DIR=${ASAN_DIR:-build-asan}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
CC=clang CXX=clang++ cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-gline-tables-only -O1" -DCELLPLAN_SANITIZE=ON -DCELLPLAN_FUZZ=ON \
  -DCELLPLAN_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$ASAN_DIR" -j "$(nproc)"
phase "sanitizer build"
# Two tests run in the Release suite only: the Slurm sweeps (they wait on slurmctld; the
# same sweep code runs under the sanitizers in Sweep.*) and the 151-point seam's report
# (67 s under ASan; the other report and seam tests cover the same code), to keep .ci/run
# within its 40 minutes.
# The sanitized tests' times as measured (tests/sanitizer/CTestCostData.txt, refreshed by
# hand from a run's Testing/Temporary/) tell ctest which to start first, the longest, so
# that both cores finish together; a fresh clone has no times of its own.
mkdir -p "$ASAN_DIR/Testing/Temporary"
[ -f "$ASAN_DIR/Testing/Temporary/CTestCostData.txt" ] ||
  cp tests/sanitizer/CTestCostData.txt "$ASAN_DIR/Testing/Temporary/"
CELLPLAN_TOPP_SOAK=200 CELLPLAN_PLAN_SOAK=120 \
  ctest --test-dir "$ASAN_DIR" --output-on-failure -j "$(nproc)" --timeout 1200 \
    -E '^(LocalSlurm\.|Report\.ALargeJobsReportIsBoundedAndStillWorks$)'
phase "sanitizer suite"

# Fuzzing: each harness for a short run with the seed corpora, from the sanitizer build.
# A fixed seed, so the test command fails on the same commit every time or never (the
# time limit only cuts the same sequence of inputs shorter or longer); long runs with a
# new seed each are scripts/fuzz.sh on its own.
FUZZ_DIR=$ASAN_DIR scripts/fuzz.sh "${CELLPLAN_FUZZ_SECONDS:-15}" -seed="${CELLPLAN_FUZZ_SEED:-1}"
phase "fuzzing"
