#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite through ctest (Quick start, 2nd
# command; .ci/run calls it): the release build, then the same suite under ASan + UBSan.
# `--fast` runs the release build's suite only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
presets=(default asan)
[ "${1:-}" = "--fast" ] && presets=(default)
for preset in "${presets[@]}"; do
  echo "== ctest --preset $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  ctest --preset "$preset" -j"$(nproc)"
done
