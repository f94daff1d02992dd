#!/usr/bin/env bash
# facemote info: every shared file reads (exit 0) with the expected report lines; a missing and a
# malformed file exit 2 naming the file (and line); a generated clip reports the portable dialect.
# Usage: bash info.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -u
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/counting.bash"
expect_line() {  # expect_line FILE PATTERN (grep -E)
  grep -Eq -- "$2" "$1" || fail "$(basename "$1"): no line matching '$2'"
}

mapfile -t files < <(find "$data" -name '*.fap' | sort)
[ "${#files[@]}" -ge 9 ] || fail "expected 9 shared .fap files, found ${#files[@]}"
for f in "${files[@]}"; do
  out="$tmp/$(basename "$f").txt"
  "$bin" info "$f" >"$out" 2>&1 || fail "info $f exited $?"
  expect_line "$out" "^$f\$"
  expect_line "$out" '^  frames: [0-9]+$'
  expect_line "$out" '^  fps: [0-9.]+$'
  expect_line "$out" '^  duration: [0-9.]+ s$'
  expect_line "$out" '^  dialect: (68|69)-entry masks, (integer|decimal) values, '
  expect_line "$out" '^  animated FAPs: [0-9]+$'
  expect_line "$out" '^  FAP  name +unit +min +max +frames$'
  expect_line "$out" '^ +3  open_jaw +MNS '
done

beg="$tmp/beg.fap.txt"
expect_line "$beg" '^  frames: 107$'
expect_line "$beg" '^  duration: 4.28 s$'
expect_line "$beg" 'CRLF line endings, trailing spaces$'
expect_line "$beg" '^  animated FAPs: 48$'
expect_line "$beg" '^ +19  close_t_l_eyelid +IRISD +0 +1024 +6$'
expect_line "$tmp/greta-69mask.fap.txt" '^  dialect: 69-entry masks, integer values, no comments, LF'
expect_line "$tmp/decimal-values-2997fps.fap.txt" '^  fps: 29.97$'
expect_line "$tmp/decimal-values-2997fps.fap.txt" 'decimal values'
expect_line "$tmp/high-level-and-comments.fap.txt" '^  viseme \(FAP 1\) masked frames: [1-9]'

# Several files in one call: one report each.
"$bin" info "${files[@]}" >"$tmp/all.txt" 2>&1 || fail "info on all files exited $?"
[ "$(grep -c '^  frames: ' "$tmp/all.txt")" -eq "${#files[@]}" ] || fail "not one report per file"

# Bad input: exit 2 and a message naming the file (and the line).
"$bin" info "$tmp/missing.fap" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ "$rc" -eq 2 ] || fail "missing file: exit $rc, expected 2"
grep -q "missing.fap" "$tmp/err" || fail "missing file: message does not name it: $(cat "$tmp/err")"
printf '2.1 bad 25 2\n0 0 1\n0 5\n' >"$tmp/bad.fap"
"$bin" info "$tmp/bad.fap" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ "$rc" -eq 2 ] || fail "malformed file: exit $rc, expected 2"
grep -q "bad.fap:2:" "$tmp/err" || fail "malformed file: message lacks FILE:LINE: $(cat "$tmp/err")"
"$bin" info >"$tmp/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "no file: exit $rc, expected 2"

# A generated clip is in the portable dialect.
"$bin" synth -o "$tmp/synth" --count 1 --frames 50 >/dev/null || fail "synth exited $?"
"$bin" info "$tmp/synth/synth_000.fap" >"$tmp/synth.txt" 2>&1 || fail "info on synth exited $?"
expect_line "$tmp/synth.txt" '^  frames: 50$'
expect_line "$tmp/synth.txt" '^  fps: 25$'
expect_line "$tmp/synth.txt" '^  dialect: 68-entry masks, integer values, no comments, LF line endings, no trailing spaces$'
expect_line "$tmp/synth.txt" '^ +3  open_jaw +MNS '
expect_line "$tmp/synth.txt" '^ +48  head_pitch +AU '

finish
