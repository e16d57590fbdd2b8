#!/bin/bash
# One slot reader round's training and export, shared by the round scripts (train_slot_reader_more.sh,
# train_slot_reader_round3.sh):
#   bash scripts/slot_reader_round.sh CONFIG RUN MODEL_DIR VERSION
# trains CONFIG (its out_dir is runs/RUN) logging to runs/RUN.log, then exports runs/RUN/ckpt.pt as VERSION into the
# candidate folder MODEL_DIR (service/models is not touched). Resumable: rerun the round script to continue.
set -e
cd "$(dirname "$0")/.."  # the repository root
config=$1 run=$2 model_dir=$3 version=$4
.venv/bin/sewingldm train reader --config "$config" >> "runs/$run.log" 2>&1 || {
  rc=$?  # 3: stopped at max_minutes before max_steps, checkpoint saved; the export waits for the whole schedule
  [ "$rc" -eq 3 ] && echo "the reader stopped at max_minutes (runs/$run.log): raise it in $config and rerun to continue" >&2
  exit "$rc"
}
bash scripts/candidate_models.sh "$model_dir"
.venv/bin/sewingldm export slot-reader --ckpt "runs/$run/ckpt.pt" --model-dir "$model_dir" --version "$version"
