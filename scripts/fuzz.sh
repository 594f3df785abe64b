#!/usr/bin/env bash
# The libFuzzer harnesses (tests/fuzz): builds them with clang in build-fuzz/ (every
# cellplan target instrumented with ASan and UBSan), seeds a corpus per harness from the
# repository's cells, URDFs and meshes, and runs each for SECONDS (default 60). Exit
# status 1 when a harness finds a crash, a leak or a hang (the input is kept in
# build-fuzz/findings/).
#   scripts/fuzz.sh [SECONDS] [extra libFuzzer flags, e.g. -runs=1000000]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
shift || true
FUZZ_DIR=${FUZZ_DIR:-build-fuzz}
mkdir -p "$FUZZ_DIR"
# A build already configured with the harnesses (scripts/test.sh's sanitizer build) is
# used as it is; otherwise a standalone fuzz build, every target instrumented.
if ! grep -qs '^CELLPLAN_FUZZ:BOOL=ON' "$FUZZ_DIR/CMakeCache.txt"; then
  CC=clang CXX=clang++ cmake -S . -B "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCELLPLAN_FUZZ=ON \
    -DCELLPLAN_BUILD_TESTS=OFF -DCELLPLAN_BUILD_BENCHMARKS=OFF > "$FUZZ_DIR/configure.log" 2>&1 ||
    { cat "$FUZZ_DIR/configure.log"; exit 2; }
fi
cmake --build "$FUZZ_DIR" -j "$(nproc)" --target fuzz_cell_loader fuzz_urdf_loader fuzz_mesh_loader fuzz_sweep_file fuzz_export
mkdir -p "$FUZZ_DIR/findings"
status=0
for h in cell_loader urdf_loader mesh_loader sweep_file export; do
  corpus="$FUZZ_DIR/corpus/$h"
  mkdir -p "$corpus"
  case $h in
    cell_loader) cp cells/*.yaml "$corpus/" ;;
    sweep_file) cp cells/sweeps/*.yaml "$corpus/" ;;
    # The export harness: its seeds are in tests/fuzz/regressions/export (hostile names, a plan.json).
    export) ;;
    urdf_loader) cp cells/robots/*.urdf "$corpus/" ;;
    # The mesh harness takes the format from the first byte (0 STL, 1 OBJ, 2 PLY, 3 DAE).
    mesh_loader) for f in meshes/*.stl meshes/*/*.stl; do
                   { printf '\x00'; cat "$f"; } > "$corpus/$(basename "$f")"
                 done ;;
  esac
  cp tests/fuzz/regressions/$h/* "$corpus/" 2>/dev/null || true  # earlier findings, fixed
  echo "fuzz: $h for ${SECONDS_EACH} s"
  if ! LSAN_OPTIONS=suppressions=$PWD/tests/sanitizer/lsan.supp \
       "$FUZZ_DIR/tests/fuzz/fuzz_$h" "$corpus" -max_total_time="$SECONDS_EACH" -timeout=20 -rss_limit_mb=2048 \
       -max_len=65536 -artifact_prefix="$FUZZ_DIR/findings/$h-" -print_final_stats=1 "$@" \
       > "$FUZZ_DIR/$h.log" 2>&1; then
    echo "fuzz: $h FAILED (see $FUZZ_DIR/$h.log and $FUZZ_DIR/findings/)"
    tail -40 "$FUZZ_DIR/$h.log"
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$FUZZ_DIR/$h.log" | sed "s/^/fuzz: $h: /" || true
done
exit $status
