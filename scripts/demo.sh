#!/usr/bin/env bash
# The main job on the project's own embedded default data (Quick start, 1st command): installs
# dependencies, builds, generates the default clips and augments them with drawn Effort parameter
# sets into a NumPy dataset in one batch (--backend auto: the CPU reference below the measured
# crossover in samples, as this run is, else Vulkan), loads it with numpy, and plots one clip
# under the paper's Table 2 settings. Outputs: out/demo/.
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
# 8 clips x 200 scrambled-Sobol' parameter sets = 1,600 jobs, one NumPy dataset
# (docs/datasets.md).
"$bin" augment "$out/clips" -o "$out/dataset" --ranges "$out/ranges.json" --count 200 --seed 1 \
  --format npy
# Debian's python3, which setup.sh gives numpy (not whichever python3 is first on PATH).
"${FACEMOTE_PYTHON3:-/usr/bin/python3}" docs/examples/load_dataset.py "$out/dataset"
# The paper's Table 2 settings on one clip, as FAP files, and their plot.
"$bin" sweep "$out/clips/synth_000.fap" -o "$out/presets" --ranges "$out/ranges.json" \
  --preset indirect-sustained,direct-strong,free
s=$out/presets/synth_000
"$bin" plot "$out/clips/synth_000.fap" "$s/s-1.00_w+0.00_t-1.00_f+0.00.fap" \
  "$s/s+0.50_w+1.00_t+0.00_f+0.00.fap" "$s/s+0.00_w+0.00_t+0.00_f-1.00.fap" \
  --fap open_jaw,raise_l_cornerlip,raise_l_i_eyebrow,close_t_l_eyelid \
  --title "synth_000: input, indirect-sustained, direct-strong, free" -o "$out/synth_000-presets.png"
echo "demo: the NumPy dataset is in $out/dataset (outputs.npy, params.npy, inputs.npy, ...;" \
  "dataset.json says what each holds)"
echo "demo: load it with numpy alone: python3 docs/examples/load_dataset.py $out/dataset" \
  "(or numpy.load(\"$out/dataset/outputs.npy\", mmap_mode=\"r\"))"
echo "demo: plot: $out/synth_000-presets.png"
