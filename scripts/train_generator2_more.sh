#!/bin/bash
# Generator 2 trained further (session 17) from the installed pattern-diffusion 1.3.0, whose checkpoints were lost:
#   nohup bash scripts/train_generator2_more.sh > runs/train_generator2_more.out 2>&1 &
# 1. the data (scripts/generator2_data.sh); 2. the checkpoint rebuilt from the installed ONNX files;
# 3. step 1 continued (diffusion_text2_more.yaml), 4. step 2 continued (diffusion_cond2_more.yaml);
# 5. the export into a candidate folder (runs/models_gen2_more; service/models is not touched).
# Each stage resumes or skips what exists. Whether it ships is decided on `evaluate generate`, by hand.
set -e
cd "$(dirname "$0")/.."  # the repository root
THREADS="${TRAIN_THREADS:-2}"
CANDIDATE=runs/models_gen2_more
bash scripts/generator2_data.sh
[ -f runs/dit2_cond_recovered.pt ] || .venv/bin/sewingldm export diffusion --recover-to runs/dit2_cond_recovered.pt
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_text2_more.yaml --threads "$THREADS" >> runs/dit2_text_more.log 2>&1
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_cond2_more.yaml --threads "$THREADS" >> runs/dit2_cond_more.log 2>&1
bash scripts/candidate_models.sh "$CANDIDATE"
.venv/bin/sewingldm export diffusion --ckpt runs/dit2_cond_more/ckpt.pt --model-dir "$CANDIDATE" --version 1.4.0 > runs/gen2_more_export.log 2>&1
echo "generator 2, trained further: exported into $CANDIDATE"
