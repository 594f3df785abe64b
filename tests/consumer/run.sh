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
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j "$(nproc)" > "$work/build.log" || { tail -50 "$work/build.log"; exit 1; }
cell="$src/cells/paper_pick_place.yaml"
got=$("$work/build/cellplan_consumer" "$cell")
"$work/prefix/bin/cellplan" plan "$cell" --out "$work/plan" --quiet
want=$(python3 -c 'import json, sys; print(repr(json.load(open(sys.argv[1]))["duration"]))' "$work/plan/plan.json")
echo "consumer: cycle time $got s; installed CLI: $want s"
python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) == float(sys.argv[2]) else 1)' "$got" "$want" ||
  { echo "consumer: the installed library and CLI disagree"; exit 1; }
