#!/usr/bin/env bash
# The main job on the project's own embedded default data (Quick start, 1st command): installs
# dependencies, builds, generates the default clips and runs facemote on them. Outputs: out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default
out=out/demo
rm -rf "$out"
mkdir -p "$out"
./build/facemote synth -o "$out/clips" --count 8 --seed 1
./build/facemote info "$out/clips/synth_000.fap"
