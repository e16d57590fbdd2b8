#!/bin/bash
# The sketch reader's data and training (resumable: rerun to continue), logging to runs/*.log:
# the shared samples with the engine's body-varied pairs (links in runs/combined; scripts/engine_data.sh), plus every design
# with an upper garment re-made on one more sampled body (hoods and tops are few), each drawn 4 times as worn
# and once laid flat (the drape of session 12); then `sewingldm train reader` with two seeds, exported as one ensemble
# into runs/models_reader (service/models is not touched).
set -e
cd "$(dirname "$0")/.."  # the repository root
SRC="${GARMENTCODEDATA:-../shared/data/garmentcodedata}"
bash scripts/engine_data.sh --pairs-only
[ -d runs/combined ] || bash scripts/link_samples.sh runs/combined "$SRC" runs/engine_bodies
if [ ! -d runs/engine_tops ]; then
  bash scripts/top_designs.sh runs/top_designs "$SRC"
  .venv/bin/sewingldm engine sample --designs runs/top_designs --bodies 1 --seed 11 --out runs/engine_tops > runs/engine_tops.log 2>&1
fi
[ -f runs/reader_base/reader_set.json ] || .venv/bin/sewingldm dataset reader --src runs/combined --out runs/reader_base --variants 4 > runs/reader_base.log 2>&1
[ -f runs/reader_tops/reader_set.json ] || .venv/bin/sewingldm dataset reader --src runs/engine_tops --out runs/reader_tops --variants 4 > runs/reader_tops.log 2>&1
# Two seeds side by side, one thread each (faster on two cores than one after the other at two threads).
.venv/bin/sewingldm train reader --config model_export/configs/reader_hang.yaml >> runs/reader_h0.log 2>&1 &
first=$!
.venv/bin/sewingldm train reader --config model_export/configs/reader_hang_seed1.yaml >> runs/reader_h1.log 2>&1 &
second=$!
wait "$first"; wait "$second"  # each by its id, so that set -e stops the script when either run fails
# Into a candidate folder; sketch-reader 1.1.0 is these two with the two members of 1.0.0, whose checkpoints are gone:
#   sewingldm export reader --ckpt runs/reader_h0/ckpt.pt,runs/reader_h1/ckpt.pt --version 1.1.0 --keep-installed
# (run on 1.0.0's folder; docs/results.md, session 12).
bash scripts/candidate_models.sh runs/models_reader
.venv/bin/sewingldm export reader --ckpt runs/reader_h0/ckpt.pt,runs/reader_h1/ckpt.pt --model-dir runs/models_reader --version 1.1.0
