#!/usr/bin/env bash
# Regenerates the plots in docs/img/ (docs/algorithm.md, "What the presets do"): each Table 2
# preset applied by the CPU reference to the shared real clip beg.fap, against the original.
# Usage: bash scripts/doc_plots.sh [BUILD_DIR]   (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/facemote"
clip=../shared/data/fap/xface/beg.fap
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p docs/img
faps=open_jaw,raise_b_midlip,raise_l_i_eyebrow,squeeze_l_eyebrow,close_t_l_eyelid,yaw_l_eyeball
for preset in neutral indirect-sustained direct-strong free; do
  "$bin" apply "$clip" -o "$tmp/beg-$preset.fap" --preset "$preset" --backend cpu
done
for preset in indirect-sustained direct-strong free; do
  "$bin" plot "$tmp/beg-neutral.fap" "$tmp/beg-$preset.fap" --fap "$faps" --label input --label "$preset" \
    --title "beg.fap: neutral (the input) and $preset" -o "docs/img/beg-$preset.png"
done
