#!/bin/bash
# The data of generator 2's step 1: the shared samples plus 7,000 random designs from the garment engine on the
# mean body (where every shared sample is, so that a prompt, which says nothing of the body, maps to one garment),
# built into runs/dataset4 (captions, sketches on the geometric drape, body vectors). Skips what exists.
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
