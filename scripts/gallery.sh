#!/usr/bin/env bash
# Regenerates docs/gallery/: the grasp drawings and sweep plots of Yamada 2015,
# Examples 1-6 (examples/gallery.rs). With PNG=1, also writes a PNG next to every SVG
# for a quick look (not committed; rendered by resvg, the renderer of `graspstab draw -o
# x.png`).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-docs/gallery}"
cargo run --quiet --release --example gallery -- "$OUT"
