#!/usr/bin/env bash
# Regenerates docs/img/beg-presets-face.png (docs/preview.md, "The presets as faces"): the shared
# real clip beg.fap and its three Table 2 variants, applied by the CPU reference in one sweep,
# drawn as faces side by side at the moments where they differ most.
# Usage: bash scripts/doc_preview.sh [BUILD_DIR]   (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/facemote"
clip=../shared/data/fap/xface/beg.fap
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p docs/img
"$bin" sweep "$clip" -o "$tmp/sweep" --preset neutral,indirect-sustained,direct-strong,free \
  --backend cpu 2>/dev/null
# Jobs 1-3 are the presets after neutral (job 0); the input clip is the first row.
"$bin" preview "$tmp/sweep" --jobs 1,2,3 --at 0.48,0.96,1.28,1.68,2.2,3.6 --size 224 \
  --label "beg.fap (the input)" --label indirect-sustained --label direct-strong --label free \
  -o docs/img/beg-presets-face.png
