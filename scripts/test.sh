#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite through ctest (Quick start, 2nd).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default
ctest --preset default -j"$(nproc)"
