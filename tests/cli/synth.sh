#!/usr/bin/env bash
# facemote synth: writes DIR/synth_000.fap ... (creating DIR), byte-identical for the same seed,
# readable by info; bad arguments exit 2.
# Usage: bash synth.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -u
bin=$1
source "$(dirname "${BASH_SOURCE[0]}")/counting.bash"

"$bin" synth -o "$tmp/a/nested" >"$tmp/out" || fail "synth with defaults exited $?"
for i in 000 001 002 003 004 005 006 007; do
  [ -s "$tmp/a/nested/synth_$i.fap" ] || fail "default run did not write synth_$i.fap"
done
[ "$(ls -A "$tmp/a/nested" | wc -l)" -eq 8 ] || fail "expected exactly 8 files: $(ls -A "$tmp/a/nested")"
grep -q "synth_000.fap" "$tmp/out" || fail "written paths are not listed"
head -1 "$tmp/a/nested/synth_000.fap" | grep -qx "2.1 synth_000_sym_s1 25 250" ||
  fail "header: $(head -1 "$tmp/a/nested/synth_000.fap")"
head -1 "$tmp/a/nested/synth_001.fap" | grep -qx "2.1 synth_001_asym_s1 25 250" ||
  fail "header: $(head -1 "$tmp/a/nested/synth_001.fap")"

"$bin" synth -o "$tmp/b" --seed 1 >/dev/null || fail "synth --seed 1 exited $?"
for f in "$tmp"/a/nested/*.fap; do
  cmp -s "$f" "$tmp/b/$(basename "$f")" || fail "same seed, different $(basename "$f")"
done
"$bin" synth -o "$tmp/c" --seed 2 --count 2 >/dev/null || fail "synth --seed 2 exited $?"
cmp -s "$tmp/a/nested/synth_000.fap" "$tmp/c/synth_000.fap" && fail "seed 2 wrote seed 1's clip"

"$bin" synth -o "$tmp/d" --count 3 --seed 5 --frames 30 >/dev/null || fail "synth --frames exited $?"
[ "$(ls "$tmp/d" | wc -l)" -eq 3 ] || fail "--count 3 wrote $(ls "$tmp/d" | wc -l) files"
head -1 "$tmp/d/synth_002.fap" | grep -qx "2.1 synth_002_sym_s5 25 30" ||
  fail "header: $(head -1 "$tmp/d/synth_002.fap")"
[ "$(wc -l <"$tmp/d/synth_000.fap")" -eq 61 ] || fail "30 frames should be 61 lines"
"$bin" info "$tmp"/d/*.fap >/dev/null || fail "info cannot read the generated clips"

expect_exit2() {  # expect_exit2 DESCRIPTION ARGS...
  local what=$1
  shift
  "$bin" "$@" >/dev/null 2>"$tmp/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc, expected 2"
}
expect_exit2 "no -o" synth
expect_exit2 "--count 0" synth -o "$tmp/e" --count 0
expect_exit2 "--frames abc" synth -o "$tmp/e" --frames abc
touch "$tmp/file"
expect_exit2 "-o names a file" synth -o "$tmp/file/sub"
grep -q "$tmp/file/sub" "$tmp/err" || fail "directory error does not name it: $(cat "$tmp/err")"

finish
