#!/bin/bash
# Build the conditioned sets, then the two diffusion steps (each resumable: rerun to continue), logging to runs/*.log.
#   TRAIN_THREADS=1 bash scripts/train_generator.sh    # on a machine shared with other jobs
# Step 1 trains on the shared samples (runs/dataset); step 2 also on the garment engine's body-varied pairs
# (runs/dataset3, scripts/engine_data.sh: sketches drawn on the geometric drape).
set -e
cd "$(dirname "$0")/.."  # the repository root
THREADS="${TRAIN_THREADS:-2}"
if [ ! -f runs/dataset/index.json ]; then
  .venv/bin/sewingldm dataset build --src ../shared/data/garmentcodedata --out runs/dataset > runs/dataset.log 2>&1
fi
bash scripts/engine_data.sh
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_text.yaml --threads "$THREADS" >> runs/dit_text.log 2>&1
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_cond.yaml --threads "$THREADS" >> runs/dit_cond.log 2>&1
