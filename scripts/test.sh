#!/usr/bin/env bash
# The test suite: set up (Debian packages, Release build), run every test with ctest,
# then the same suite built Debug (asserts on) with AddressSanitizer and
# UndefinedBehaviorSanitizer, then the fuzz harnesses for a short run. CELLPLAN_QUICK=1
# runs the Release suite only (for a quick local check; CI runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
if [ "${CELLPLAN_QUICK:-0}" = 1 ]; then exit 0; fi

# Sanitizers: the library, the CLI and the tests, asserts on. The soaks run shorter
# there (the Release run above does their full counts). Suppressions: third-party
# leaks only (tests/sanitizer/lsan.supp says why).
ASAN_DIR=${ASAN_DIR:-build-asan}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DCELLPLAN_SANITIZE=ON \
  -DCELLPLAN_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$ASAN_DIR" -j "$(nproc)"
# Two tests run in the Release suite only: the Slurm sweeps (they wait on slurmctld; the
# same sweep code runs under the sanitizers in Sweep.*) and the 151-point seam's report
# (67 s under ASan; the other report and seam tests cover the same code), to keep .ci/run
# within its 40 minutes.
CELLPLAN_TOPP_SOAK=200 CELLPLAN_PLAN_SOAK=120 \
  ctest --test-dir "$ASAN_DIR" --output-on-failure -j "$(nproc)" --timeout 1200 \
    -E '^(LocalSlurm\.|Report\.ALargeJobsReportIsBoundedAndStillWorks$)'

# Fuzzing: each harness for a short run with the seed corpora.
scripts/fuzz.sh "${CELLPLAN_FUZZ_SECONDS:-15}"
