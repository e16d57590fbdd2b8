#!/bin/bash
# Links to every shared design with an upper garment (the sources of the engine's top re-makes and hooded-top
# edits: tops and hoods are few in GarmentCodeData); made anew each time.
#   bash scripts/top_designs.sh OUT_DIR [SOURCE_DIR]
set -e
cd "$(dirname "$0")/.."  # the repository root
OUT="${1:?usage: scripts/top_designs.sh OUT_DIR [SOURCE_DIR]}"
SRC="${2:-${GARMENTCODEDATA:-../shared/data/garmentcodedata}}"
rm -rf "$OUT" && mkdir -p "$OUT"
.venv/bin/python - "$SRC" "$OUT" <<'PY'
import sys
from pathlib import Path
from model_export.data import find_samples
from model_export.dataset import sample_design
from service.conditions.attributes import NONE, design_attributes
src, out = sys.argv[1], Path(sys.argv[2])
for sample in find_samples(src):
    if design_attributes(sample_design(sample)).top not in (None, NONE):  # links, not copies
        (out / sample.sample_id).symlink_to(sample.specification.parent.resolve())
PY
