#!/usr/bin/env bash
# The main job: set up, build, and plan the paper's cell into out/paper_pick_place/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
OUT=${1:-out/paper_pick_place}
build/cellplan plan cells/paper_pick_place.yaml --out "$OUT"
echo "run: outputs written to $OUT/"
