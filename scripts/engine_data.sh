#!/bin/bash
# The conditioned set of step 2: the shared samples plus the garment engine's body-varied pairs (each design
# re-made on two sampled bodies), built into runs/dataset3 (sketches on the geometric drape). Skips what exists.
#   bash scripts/engine_data.sh               # the pairs (runs/engine_bodies) and runs/dataset3
#   bash scripts/engine_data.sh --pairs-only  # the pairs alone (generator 2 builds its own sets from them)
set -e
cd "$(dirname "$0")/.."  # the repository root
SRC="${GARMENTCODEDATA:-../shared/data/garmentcodedata}"
if [ ! -d runs/engine_bodies ]; then
  .venv/bin/sewingldm engine sample --designs "$SRC" --bodies 2 --seed 7 --out runs/engine_bodies > runs/engine_bodies.log 2>&1
fi
if [ "${1:-}" != "--pairs-only" ] && [ ! -f runs/dataset3/index.json ]; then
  bash scripts/build_combined.sh runs/combined runs/dataset3 "$SRC" runs/engine_bodies
fi
