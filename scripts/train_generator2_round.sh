#!/bin/bash
# One further round of training generator 2 (sessions 18 on), from the checkpoints its configs name:
#   nohup bash scripts/train_generator2_round.sh r3 1.5.0 > runs/train_generator2_r3.out 2>&1 &
# ROUND names the configs (model_export/configs/diffusion_text2_ROUND.yaml, fusion_pretrain_ROUND.yaml,
# diffusion_cond2_ROUND.yaml) and the candidate folder (runs/models_gen2_ROUND); VERSION is the version it is exported as.
# 1. the data (scripts/generator2_data.sh skips what exists); 2. step 1 continued; 3. the fusion pretrained on
# sketch -> latent (session 20); 4. step 2; 5. the export into the candidate folder (service/models is not touched).
# Stages 2 and 3 run where the round has their config: round r4f, for one, takes round 4's step 1 as it is. Each
# training stage resumes from its own checkpoint. Whether it ships is decided on `evaluate generate`, by hand. A lost
# checkpoint is rebuilt from an installed export with `sewingldm export diffusion --recover-to PATH`.
set -e
cd "$(dirname "$0")/.."  # the repository root
ROUND="${1:?usage: scripts/train_generator2_round.sh ROUND VERSION}"
VERSION="${2:?usage: scripts/train_generator2_round.sh ROUND VERSION}"
THREADS="${TRAIN_THREADS:-2}"
CANDIDATE="runs/models_gen2_$ROUND"
bash scripts/generator2_data.sh
if [ -f "model_export/configs/diffusion_text2_$ROUND.yaml" ]; then
  .venv/bin/sewingldm train diffusion --config "model_export/configs/diffusion_text2_$ROUND.yaml" --threads "$THREADS" >> "runs/dit2_text_$ROUND.log" 2>&1
fi
if [ -f "model_export/configs/fusion_pretrain_$ROUND.yaml" ]; then
  .venv/bin/sewingldm train fusion --config "model_export/configs/fusion_pretrain_$ROUND.yaml" --threads "$THREADS" >> "runs/fusion_pretrain_$ROUND.log" 2>&1
fi
.venv/bin/sewingldm train diffusion --config "model_export/configs/diffusion_cond2_$ROUND.yaml" --threads "$THREADS" >> "runs/dit2_cond_$ROUND.log" 2>&1
bash scripts/candidate_models.sh "$CANDIDATE"
.venv/bin/sewingldm export diffusion --ckpt "runs/dit2_cond_$ROUND/ckpt.pt" --model-dir "$CANDIDATE" --version "$VERSION" > "runs/gen2_${ROUND}_export.log" 2>&1
echo "generator 2, round $ROUND: exported into $CANDIDATE as $VERSION"
