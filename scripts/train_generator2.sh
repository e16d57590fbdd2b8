#!/bin/bash
# Generator 2 (pattern-diffusion 1.3.0, the installed auto-encoder's latent), end to end; every stage resumes
# or skips what exists, so a rerun after an interruption continues where it stopped:
#   nohup bash scripts/train_generator2.sh > runs/train_generator2.out 2>&1 &
# 1. the data (scripts/generator2_data.sh: runs/dataset4 for step 1, runs/dataset6 for step 2);
# 2. step 1, text (model_export/configs/diffusion_text2.yaml -> runs/dit2_text, log runs/dit2_text.log);
# 3. step 2, sketch and body (diffusion_cond2.yaml -> runs/dit2_cond, log runs/dit2_cond.log);
# 4. the export into a candidate folder (runs/models_gen2; service/models is not touched);
# 5. the comparison with the installed generator on the validation split, per condition set
#    (runs/gen2_eval_<conditions>.json against runs/gen1_eval_<conditions>.json), the body response and the
#    sketch recognition benchmarks (runs/gen2_*.log).
# Whether it ships is decided on those figures (docs/results.md), by hand.
set -e
cd "$(dirname "$0")/.."  # the repository root
THREADS="${TRAIN_THREADS:-2}"
SRC="${GARMENTCODEDATA:-../shared/data/garmentcodedata}"
CANDIDATE=runs/models_gen2
mkdir -p runs
bash scripts/generator2_data.sh
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_text2.yaml --threads "$THREADS" >> runs/dit2_text.log 2>&1
.venv/bin/sewingldm train diffusion --config model_export/configs/diffusion_cond2.yaml --threads "$THREADS" >> runs/dit2_cond.log 2>&1
bash scripts/candidate_models.sh "$CANDIDATE"
.venv/bin/sewingldm export diffusion --ckpt runs/dit2_cond/ckpt.pt --model-dir "$CANDIDATE" --version 1.3.0 > runs/gen2_export.log 2>&1
for conditions in text,sketch,body text,body sketch; do
  tag="${conditions//,/_}"
  for pair in "gen2:$CANDIDATE" "gen1:service/models"; do
    name="${pair%%:*}" dir="${pair#*:}"
    if [ ! -f "runs/${name}_eval_${tag}.json" ]; then
      .venv/bin/sewingldm evaluate generate --data "$SRC" --split validation --limit 30 --diversity-seeds 2 \
        --conditions "$conditions" --model-dir "$dir" --json "runs/${name}_eval_${tag}.json" > "runs/${name}_eval_${tag}.log" 2>&1
    fi
  done
done
.venv/bin/python benchmarks/body_response.py --bodies 6 --seeds 2 --model-dir "$CANDIDATE" > runs/gen2_body_response.log 2>&1
.venv/bin/python benchmarks/sketch_recognition.py --seeds 1 --model-dir "$CANDIDATE" > runs/gen2_sketch_recognition.log 2>&1
echo "generator 2: done; figures in runs/gen2_*.log and runs/gen*_eval_*.json"
