#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite through ctest (Quick start, 2nd
# command; .ci/run calls it): the release build, then the same suite under ASan + UBSan, then
# the whole project built with clang (the fuzz preset) and each libFuzzer target run briefly
# (scripts/fuzz.sh), and the clang-format check. `--fast` runs the release build's suite only.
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
[ "${1:-}" = "--fast" ] && exit 0
echo "== clang: the whole project (fuzz preset), then each fuzz target for 20 s"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
bash scripts/fuzz.sh 20
echo "== clang-format"
bash scripts/check_format.sh
