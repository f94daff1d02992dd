#!/usr/bin/env bash
# Installs every build and test dependency from Debian packages. Idempotent: a second run
# installs nothing and takes a few seconds.
set -euo pipefail
packages=(
  cmake g++ ninja-build pkg-config
  mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers vulkan-tools
  glslang-tools glslang-dev libvulkan-volk-dev libglm-dev googletest libgtest-dev
  libcli11-dev nlohmann-json3-dev libcairo2-dev libxxhash-dev xxhash libbenchmark-dev jq
  python3 python3-numpy python3-matplotlib ffmpeg  # matplotlib: scripts/plot_scaling.py
  slurm-wlm munge  # scripts/slurm_cluster.sh: a one-node Slurm for tests/cli/slurm.sh
  clang libclang-rt-14-dev clang-format  # scripts/fuzz.sh (libFuzzer), the format check
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
