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
  # One folder of both (links, not copies): the dataset build reads a single GarmentCodeData-layout folder.
  rm -rf runs/combined_mean && mkdir -p runs/combined_mean
  cp -rs "$(realpath "$SRC")"/* runs/combined_mean/
  cp -rs "$(realpath runs/engine_mean)"/* runs/combined_mean/
  .venv/bin/sewingldm dataset build --src runs/combined_mean --out runs/dataset4 > runs/dataset4.log 2>&1
fi
if [ ! -d runs/engine_bodies ]; then
  bash scripts/engine_data.sh --pairs-only
fi
if [ ! -f runs/dataset5/index.json ]; then
  rm -rf runs/combined_cond2 && mkdir -p runs/combined_cond2
  cp -rs "$(realpath "$SRC")"/* runs/combined_cond2/
  cp -rs "$(realpath runs/engine_mean)"/* runs/combined_cond2/
  cp -rs "$(realpath runs/engine_bodies)"/* runs/combined_cond2/
  .venv/bin/sewingldm dataset build --src runs/combined_cond2 --out runs/dataset5 > runs/dataset5.log 2>&1
fi
