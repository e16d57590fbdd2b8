#!/bin/bash
# A built set from several GarmentCodeData-layout folders: one folder of links to all their samples
# (scripts/link_samples.sh), then `sewingldm dataset build` into OUT, logged to OUT.log.
#   bash scripts/build_combined.sh LINKS_DIR OUT_DIR SOURCE_DIR...
set -e
cd "$(dirname "$0")/.."  # the repository root
LINKS="${1:?usage: scripts/build_combined.sh LINKS_DIR OUT_DIR SOURCE_DIR...}" OUT="${2:?usage: scripts/build_combined.sh LINKS_DIR OUT_DIR SOURCE_DIR...}"
shift 2
bash scripts/link_samples.sh "$LINKS" "$@"
.venv/bin/sewingldm dataset build --src "$LINKS" --out "$OUT" > "$OUT.log" 2>&1
