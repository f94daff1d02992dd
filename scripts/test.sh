#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite through ctest (Quick start, 2nd
# command; .ci/run calls it): the release build with GCC, then the same suite built with clang
# under ASan + UBSan at -O1 (the asan preset, which also builds the libFuzzer targets, so one
# build proves clang, the sanitizers and the fuzzers), each libFuzzer target run briefly
# (scripts/fuzz.sh), and the clang-format check. `--fast` runs the release build's suite only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# stage NAME: prints how long the previous stage took, wall and CPU (user + sys of the commands
# it ran, which a loaded machine moves far less), so CI logs show where the time goes.
cpu_file=$(mktemp)
trap 'rm -f "$cpu_file"' EXIT
# cpu_now: sets cpu to the children's user + sys so far, in ms (`times` run in this shell: in a
# command substitution it would report the forked subshell's).
cpu_now() {
  times >"$cpu_file"
  cpu=$(awk 'NR == 2 { for (i = 1; i <= 2; i++) { split($i, t, /[ms]/); n += t[1] * 60000 + t[2] * 1000 } }
             END { printf "%d", n }' "$cpu_file")
}
stage_start=$SECONDS
cpu_now; stage_cpu=$cpu
stage() {
  cpu_now
  echo "== (${1:-end}; the stage before took $((SECONDS - stage_start)) s, $(((cpu - stage_cpu) / 1000)) s CPU)"
  stage_start=$SECONDS; stage_cpu=$cpu
}
presets=(default asan)
[ "${1:-}" = "--fast" ] && presets=(default)
for preset in "${presets[@]}"; do
  stage "build --preset $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
  stage "ctest --preset $preset"
  ctest --preset "$preset" -j"$(nproc)"
done
[ "${1:-}" = "--fast" ] && exit 0
stage "each fuzz target for 20 s"
bash scripts/fuzz.sh 20
stage "clang-format"
bash scripts/check_format.sh
stage
