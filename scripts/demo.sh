#!/usr/bin/env bash
# The main job on the project's own embedded default data (Quick start, 1st command): installs
# dependencies, builds, generates the default clips and sweeps an Effort grid over them in one
# batch (Vulkan when a device can be made, lavapipe where there is no GPU; else the CPU
# reference). Outputs: out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default
bin=./build/facemote
out=out/demo
rm -rf "$out"
mkdir -p "$out"
"$bin" synth -o "$out/clips" --count 8 --seed 1
"$bin" ranges "$out/clips" -o "$out/ranges.json"
# 8 clips x a 4 x 3 x 5 x 3 grid = 1,440 jobs; the grid holds the paper's Table 2 settings.
"$bin" sweep "$out/clips" -o "$out/sweep" --ranges "$out/ranges.json" \
  --space=-1,0,0.5,1 --weight=-1,0,1 --time=-1:1:5 --flow=-1,0,1
s=$out/sweep/synth_000
"$bin" plot "$out/clips/synth_000.fap" "$s/s-1.00_w+0.00_t-1.00_f+0.00.fap" \
  "$s/s+0.50_w+1.00_t+0.00_f+0.00.fap" "$s/s+0.00_w+0.00_t+0.00_f-1.00.fap" \
  --fap open_jaw,raise_l_cornerlip,raise_l_i_eyebrow,close_t_l_eyelid \
  --title "synth_000: input, indirect-sustained, direct-strong, free" -o "$out/synth_000-presets.png"
echo "demo: $(wc -l < "$out/sweep/manifest.jsonl") jobs listed in $out/sweep/manifest.jsonl;" \
  "plot: $out/synth_000-presets.png"
