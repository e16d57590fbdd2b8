#!/bin/bash
# The data of generator 2.
# Step 1 (runs/dataset4): the shared samples plus 7,000 random designs from the garment engine on the mean body
# (where every shared sample is, so that a prompt, which says nothing of the body, maps to one garment).
# Step 2 (runs/dataset6): the same plus the engine's body-varied re-makes of the shared designs
# (runs/engine_bodies, scripts/engine_data.sh), so that the body condition has something to learn from, and the
# engine's hooded-top edits of the first 1,000 shared designs with an upper garment, on a sampled body
# (runs/engine_hoodies): GarmentCodeData and the random designs hold 48 sleeved hooded tops in 9,761, and generator
# 1.2.0 gave a sleeved top without its hood for 5 of 10 drawn hoodies (session 12).
# (runs/dataset5, session 12's step-2 set, is the same without the hooded tops.)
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
if [ ! -d runs/engine_hoodies ]; then
  bash scripts/top_designs.sh runs/top_designs "$SRC"
  .venv/bin/sewingldm engine sample --designs runs/top_designs --variant hooded-top --limit 1000 --bodies 1 --seed 13 \
    --out runs/engine_hoodies > runs/engine_hoodies.log 2>&1
fi
if [ ! -f runs/dataset6/index.json ]; then
  bash scripts/build_combined.sh runs/combined_cond3 runs/dataset6 "$SRC" runs/engine_mean runs/engine_bodies runs/engine_hoodies
fi
