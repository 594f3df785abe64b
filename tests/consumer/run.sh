#!/usr/bin/env bash
# Installs the build tree BUILD into a fresh prefix, builds tests/consumer against it with
# find_package(cellplan), and checks that the program plans the paper's cell to the
# cycle time the installed CLI writes into plan.json.
#   tests/consumer/run.sh BUILD SOURCE
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/cellplan/cellplanConfig.cmake"
mkdir -p "$work/build"
# The README's C++ example (its first ```cpp block), built and run as printed.
python3 - "$src/README.md" "$work/build/readme_example.cpp" <<'PY'
import re, sys
block = re.search(r"```cpp\n(.*?)```", open(sys.argv[1]).read(), re.S)
if not block:
    sys.exit("README.md has no C++ example")
open(sys.argv[2], "w").write(block.group(1))
PY
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j "$(nproc)" > "$work/build.log" || { tail -50 "$work/build.log"; exit 1; }
cell="$src/cells/paper_pick_place.yaml"
got=$("$work/build/cellplan_consumer" "$cell")
"$work/prefix/bin/cellplan" plan "$cell" --out "$work/plan" --quiet
want=$(python3 -c 'import json, sys; print(repr(json.load(open(sys.argv[1]))["duration"]))' "$work/plan/plan.json")
readme=$(cd "$src" && "$work/build/readme_example")
echo "consumer: cycle time $got s; installed CLI: $want s; the README's example: $readme"
python3 -c 'import sys; sys.exit(0 if abs(float(sys.argv[1].split()[0]) - float(sys.argv[2])) < 1e-5 else 1)' "$readme" "$want" ||
  { echo "consumer: the README's example prints another cycle time"; exit 1; }
python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) == float(sys.argv[2]) else 1)' "$got" "$want" ||
  { echo "consumer: the installed library and CLI disagree"; exit 1; }
