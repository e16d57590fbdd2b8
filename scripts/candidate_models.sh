#!/bin/bash
# A model folder for a candidate that is not installed yet (a new auto-encoder, then the generator trained on its
# latent): the installed models and manifest copied (copies, not links: an export writes its files in place, and
# through a link it would overwrite the installed one), so that the candidate's exports
# (`sewingldm export ae --model-dir DIR`) replace only their own entries, and training (`model_dir: DIR`) and
# evaluation (`--model-dir DIR`) see the candidate with everything else as shipped. service/models is never touched.
#   bash scripts/candidate_models.sh runs/models_ae2
set -e
cd "$(dirname "$0")/.."  # the repository root
DIR="${1:?usage: scripts/candidate_models.sh DIR}"
mkdir -p "$DIR"
if [ ! -f "$DIR/manifest.json" ]; then
  cp service/models/* "$DIR/"
fi
echo "candidate model folder: $DIR"
