#!/bin/bash
# The slot reader's data and training (resumable: rerun to continue), logging to runs/*.log, exported into the
# candidate folder runs/models_slots (service/models is not touched):
# the shared samples and the first 4,500 of the engine's 7,000 random designs on the mean body (runs/engine_mean,
# also generator 2's step-1 designs), in two halves built side by side on the two cores, each drawn front and back
# (`--back`: the reader reads both views, model_export/configs/slot_reader.yaml).
set -e
cd "$(dirname "$0")/.."  # the repository root
SRC="${GARMENTCODEDATA:-../shared/data/garmentcodedata}"
if [ ! -d runs/engine_mean ]; then
  .venv/bin/sewingldm engine sample --n 7000 --seed 11 --mean-body --out runs/engine_mean > runs/engine_mean.log 2>&1
fi
[ -f runs/slots3_shared/reader_set.json ] || .venv/bin/sewingldm dataset reader --src "$SRC" --out runs/slots3_shared --variants 4 --clean 1 --back > runs/slots3_shared.log 2>&1
engine=$(realpath runs/engine_mean)
pids=()
for half in a b; do
  if [ ! -f "runs/slots3_engine_$half/reader_set.json" ]; then
    first=$([ "$half" = a ] && echo 1 || echo 2251)
    rm -rf "runs/engine_half_$half" && mkdir -p "runs/engine_half_$half"
    ls "$engine" | sed -n "${first},$((first + 2249))p" | while read -r id; do cp -rs "$engine/$id" "runs/engine_half_$half/"; done
    .venv/bin/sewingldm dataset reader --src "runs/engine_half_$half" --out "runs/slots3_engine_$half" --variants 4 --clean 1 --back > "runs/slots3_engine_$half.log" 2>&1 &
    pids+=($!)
  fi
done
for pid in "${pids[@]}"; do wait "$pid"; done  # each by its id, so that set -e stops the script when either build fails
.venv/bin/sewingldm train reader --config model_export/configs/slot_reader.yaml >> runs/slot_reader2.log 2>&1
bash scripts/candidate_models.sh runs/models_slots
.venv/bin/sewingldm export slot-reader --ckpt runs/slot_reader2/ckpt.pt --model-dir runs/models_slots --version 2.0.0
