#!/bin/bash
# Build the conditioned set, then the two diffusion steps (each resumable), logging to runs/*.log.
set -e
cd "$(dirname "$0")/.."  # the repository root
if [ ! -f runs/dataset/index.json ]; then
  .venv/bin/sewingldm dataset build --src ../shared/data/garmentcodedata --out runs/dataset > runs/dataset.log 2>&1
fi
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_text.yaml > runs/dit_text.log 2>&1
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_cond.yaml > runs/dit_cond.log 2>&1
