#!/usr/bin/env bash
# Regenerates docs/gallery/: the grasp drawings and sweep plots of Yamada 2015,
# Examples 1-6 (examples/gallery.rs), and the plan picture of
# examples/plan/yamada-example-1-plan.toml (graspstab plan --picture). With PNG=1, also
# writes a PNG next to every SVG for a quick look (not committed; rendered by resvg, the
# renderer of `graspstab draw -o x.png`).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-docs/gallery}"
cargo run --quiet --release --example gallery -- "$OUT"
# The planner's picture: Example 1's two tip angles on a 32 x 32 grid (one SVG element
# per cell: the default 64 x 64 would make a 460 kB file).
plan() {
  cargo run --quiet --release -p graspstab-cli -- plan examples/plan/yamada-example-1-plan.toml \
    --samples 1024 --top 3 --no-progress --picture "$1" > /dev/null
}
plan "$OUT/plan-example-1.svg"
if [ "${PNG:-}" = 1 ]; then
  plan "$OUT/plan-example-1.png"
fi
