#!/bin/bash
# The slot reader on 2.5 times the designs (resumable: rerun to continue), logging to runs/*.log, exported into the
# candidate folder runs/models_slots4 (service/models is not touched). Installed slot reader 2.1.0
# (scripts/train_slot_reader.sh, then slot_reader_bottoms.yaml) fits its training drawings ever better while its
# validation set stays at 59% right: it has seen too few designs. This adds the 2,500 designs of runs/engine_mean that
# it never saw and 9,000 new random mean-body designs (seed 21), in two halves drawn side by side on the two cores,
# and fine-tunes 2.1.0 on all of them (model_export/configs/slot_reader_more.yaml).
set -e
cd "$(dirname "$0")/.."  # the repository root
[ -f runs/slot_reader3/ckpt.pt ] || { echo "needs runs/slot_reader3/ckpt.pt: bash scripts/train_slot_reader.sh, then sewingldm train reader --config model_export/configs/slot_reader_bottoms.yaml" >&2; exit 1; }
[ -d runs/engine_mean ] || .venv/bin/sewingldm engine sample --n 7000 --seed 11 --mean-body --out runs/engine_mean > runs/engine_mean.log 2>&1
[ -d runs/engine_mean21 ] || .venv/bin/sewingldm engine sample --n 9000 --seed 21 --mean-body --out runs/engine_mean21 > runs/engine_mean21.log 2>&1
old=$(realpath runs/engine_mean)
new=$(realpath runs/engine_mean21)
pids=()
for half in c d; do
  if [ ! -f "runs/slots3_engine_$half/reader_set.json" ]; then
    rm -rf "runs/engine_half_$half" && mkdir -p "runs/engine_half_$half"
    if [ "$half" = c ]; then  # engine_mean's designs 4,501-7,000 (the first 4,500 are halves a and b) and 3,250 new ones
      ls "$old" | sed -n '4501,7000p' | while read -r id; do cp -rs "$old/$id" runs/engine_half_c/; done
      ls "$new" | sed -n '1,3250p' | while read -r id; do cp -rs "$new/$id" runs/engine_half_c/; done
    else
      ls "$new" | sed -n '3251,$p' | while read -r id; do cp -rs "$new/$id" runs/engine_half_d/; done
    fi
    .venv/bin/sewingldm dataset reader --src "runs/engine_half_$half" --out "runs/slots3_engine_$half" --variants 4 --clean 1 --back > "runs/slots3_engine_$half.log" 2>&1 &
    pids+=($!)
  fi
done
for pid in "${pids[@]}"; do wait "$pid"; done  # each by its id, so that set -e stops the script when either build fails
bash scripts/slot_reader_round.sh model_export/configs/slot_reader_more.yaml slot_reader4 runs/models_slots4 2.2.0
