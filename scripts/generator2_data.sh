#!/bin/bash
# The data of generator 2.
# Step 1 (runs/dataset4): the shared samples plus 7,000 random designs from the garment engine on the mean body
# (where every shared sample is, so that a prompt, which says nothing of the body, maps to one garment).
# Step 2 (runs/dataset5): the same plus the engine's body-varied re-makes of the shared designs
# (runs/engine_bodies, scripts/engine_data.sh), so that the body condition has something to learn from.
# Each is built with captions, sketches on the geometric drape and body vectors. Skips what exists.
set -e
cd "$(dirname "$0")/.."  # the repository root
SRC="${GARMENTCODEDATA:-../shared/data/garmentcodedata}"
if [ ! -d runs/engine_mean ]; then
  .venv/bin/sewingldm engine sample --n 7000 --seed 11 --mean-body --out runs/engine_mean > runs/engine_mean.log 2>&1
fi
if [ ! -f runs/dataset4/index.json ]; then
  bash scripts/build_combined.sh runs/combined_mean runs/dataset4 "$SRC" runs/engine_mean
fi
if [ ! -d runs/engine_bodies ]; then
  bash scripts/engine_data.sh --pairs-only
fi
if [ ! -f runs/dataset5/index.json ]; then
  bash scripts/build_combined.sh runs/combined_cond2 runs/dataset5 "$SRC" runs/engine_mean runs/engine_bodies
fi
