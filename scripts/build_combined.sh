#!/bin/bash
# A built set from several GarmentCodeData-layout folders: one folder of links to all their samples (links, not
# copies: the dataset build reads a single folder), then `sewingldm dataset build` into OUT, logged to OUT.log.
#   bash scripts/build_combined.sh LINKS_DIR OUT_DIR SOURCE_DIR...
set -e
cd "$(dirname "$0")/.."  # the repository root
LINKS="${1:?usage: scripts/build_combined.sh LINKS_DIR OUT_DIR SOURCE_DIR...}" OUT="${2:?usage: scripts/build_combined.sh LINKS_DIR OUT_DIR SOURCE_DIR...}"
shift 2
rm -rf "$LINKS" && mkdir -p "$LINKS"
for source in "$@"; do
  cp -rs "$(realpath "$source")"/* "$LINKS"/
done
.venv/bin/sewingldm dataset build --src "$LINKS" --out "$OUT" > "$OUT.log" 2>&1
