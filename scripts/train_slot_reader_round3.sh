#!/bin/bash
# Slot reader 2.2.0 on 6,000 more designs (resumable: rerun to continue), logging to runs/*.log, exported into the
# candidate folder runs/models_slots5 (service/models is not touched). Two sets of 3,000 random mean-body designs
# (seeds 31 and 32) are sampled and drawn side by side on the two cores, as scripts/train_slot_reader_more.sh drew its
# halves, and 2.2.0 is fine-tuned on everything (model_export/configs/slot_reader_round3.yaml). Its 2.3.0 was measured
# in session 29 and not installed (docs/results.md).
set -e
cd "$(dirname "$0")/.."  # the repository root
[ -f runs/slot_reader4/ckpt.pt ] || { echo "needs runs/slot_reader4/ckpt.pt: bash scripts/train_slot_reader_more.sh" >&2; exit 1; }
side_by_side() {  # run each command in the background, then wait on each by its id so that set -e sees a failure
  local pids=() cmd
  for cmd in "$@"; do bash -c "$cmd" & pids+=($!); done
  for pid in "${pids[@]}"; do wait "$pid"; done
}
samples=() drawings=()
for pair in 31:e 32:f; do
  seed=${pair%:*} set=${pair#*:}
  [ -d "runs/engine_mean$seed" ] || samples+=(".venv/bin/sewingldm engine sample --n 3000 --seed $seed --mean-body --out runs/engine_mean$seed > runs/engine_mean$seed.log 2>&1")
  [ -f "runs/slots3_engine_$set/reader_set.json" ] || drawings+=(".venv/bin/sewingldm dataset reader --src runs/engine_mean$seed --out runs/slots3_engine_$set --variants 4 --clean 1 --back > runs/slots3_engine_$set.log 2>&1")
done
side_by_side "${samples[@]}"
side_by_side "${drawings[@]}"
bash scripts/slot_reader_round.sh model_export/configs/slot_reader_round3.yaml slot_reader5 runs/models_slots5 2.3.0
