#!/bin/bash
# One folder of links to all the samples of several GarmentCodeData-layout folders (links, not copies: the
# dataset and reader builds read a single folder); made anew each time.
#   bash scripts/link_samples.sh LINKS_DIR SOURCE_DIR...
set -e
LINKS="${1:?usage: scripts/link_samples.sh LINKS_DIR SOURCE_DIR...}"
shift
rm -rf "$LINKS" && mkdir -p "$LINKS"
for source in "$@"; do
  cp -rs "$(realpath "$source")"/* "$LINKS"/
done
