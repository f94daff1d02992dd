#!/usr/bin/env bash
# Fails when clang-format (the committed .clang-format) would change any tracked C++ or GLSL
# source; prints the files. Run `clang-format -i FILE` to fix one.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.comp' '*.glsl')
# One clang-format for all files (one per file took 30 s in CI, nearly all of it start-up); it
# names each file it would change in a "FILE:LINE:COL: error: code should be clang-formatted".
if ! out=$(clang-format --dry-run --Werror "${files[@]}" 2>&1); then
  mapfile -t bad < <(sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' \
    <<<"$out" | sort -u)
  [ ${#bad[@]} -gt 0 ] || { printf 'clang-format failed:\n%s\n' "$out" >&2; exit 1; }
  printf 'clang-format would change:\n' >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "clang-format: ${#files[@]} files clean"
