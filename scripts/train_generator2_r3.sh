#!/bin/bash
# Generator 2, a third round of training (session 18), from session 17's checkpoints (runs/dit2_text_more,
# runs/dit2_cond_more; `scripts/train_generator2_more.sh` makes them, or `--recover-to` rebuilds one from an export):
#   nohup bash scripts/train_generator2_r3.sh > runs/train_generator2_r3.out 2>&1 &
# 1. the data (scripts/generator2_data.sh skips what exists); 2. step 1 continued (diffusion_text2_r3.yaml);
# 3. step 2 (diffusion_cond2_r3.yaml); 4. the export into a candidate folder (runs/models_gen2_r3; service/models is
# not touched). Each training stage resumes from its own checkpoint. Whether it ships is decided on `evaluate generate`.
set -e
cd "$(dirname "$0")/.."  # the repository root
THREADS="${TRAIN_THREADS:-2}"
CANDIDATE=runs/models_gen2_r3
VERSION="${VERSION:-1.5.0}"
bash scripts/generator2_data.sh
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_text2_r3.yaml --threads "$THREADS" >> runs/dit2_text_r3.log 2>&1
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_cond2_r3.yaml --threads "$THREADS" >> runs/dit2_cond_r3.log 2>&1
bash scripts/candidate_models.sh "$CANDIDATE"
.venv/bin/sewingldm export diffusion --ckpt runs/dit2_cond_r3/ckpt.pt --model-dir "$CANDIDATE" --version "$VERSION" > runs/gen2_r3_export.log 2>&1
echo "generator 2, third round: exported into $CANDIDATE"
