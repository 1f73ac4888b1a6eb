#!/usr/bin/env bash
# Regenerates docs/gallery/: the grasp drawings and sweep plots of Yamada 2015,
# Examples 1-6 (examples/gallery.rs). With rsvg-convert installed (Debian: librsvg2-bin)
# and PNG=1, also writes a PNG next to every SVG for a quick look (not committed).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-docs/gallery}"
cargo run --quiet --release --example gallery -- "$OUT"
if [ "${PNG:-0}" = 1 ]; then
  command -v rsvg-convert >/dev/null || { echo "rsvg-convert not found (apt-get install librsvg2-bin)" >&2; exit 1; }
  for svg in "$OUT"/*.svg; do
    rsvg-convert "$svg" -o "${svg%.svg}.png"
  done
  echo "PNGs written to $OUT"
fi
