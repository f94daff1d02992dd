#!/usr/bin/env bash
# --dialect and --fps: the default notes once on stderr what a known player would misread, a named
# dialect is silent and carries the clip for its player (or refuses, exit 2, before writing), and
# --fps resamples up and down before modifying.
# Usage: bash dialect.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -u
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/counting.bash"
high=$data/dialects/high-level-and-comments.fap
fractional=$data/dialects/decimal-values-2997fps.fap
beg=$data/xface/beg.fap
header() { head -n 1 "$1"; }

"$bin" apply "$high" -o "$tmp/h.fap" --weight 1 --backend cpu 2>"$tmp/err" || fail "apply exited $?"
[ "$(grep -c 'note: .*Greta reads one value for FAP 1' "$tmp/err")" -eq 1 ] ||
  fail "no single Greta note for FAP 1/2: $(cat "$tmp/err")"
"$bin" apply "$high" -o "$tmp/m.fap" --weight 1 --backend cpu --dialect mpeg4 2>"$tmp/err" ||
  fail "apply --dialect mpeg4 exited $?"
grep -q note "$tmp/err" && fail "--dialect mpeg4 is not silent: $(cat "$tmp/err")"
cmp -s "$tmp/h.fap" "$tmp/m.fap" || fail "the default and mpeg4 wrote different files"
"$bin" apply "$high" -o "$tmp/g.fap" --weight 1 --backend cpu --dialect greta 2>"$tmp/err" ||
  fail "apply --dialect greta exited $?"
awk 'NR > 1 && NR % 2 == 0 && ($1 != 0 || $2 != 0) { bad = 1 } END { exit bad }' "$tmp/g.fap" ||
  fail "--dialect greta wrote FAP 1 or 2 masked in"

"$bin" sweep "$fractional" -o "$tmp/s" --space -1,0,1 --backend cpu 2>"$tmp/err" ||
  fail "sweep exited $?"
[ "$(grep -c 'note: .*Xface stores fps as an integer' "$tmp/err")" -eq 1 ] ||
  fail "the Xface note is not said once in a sweep of 3 jobs: $(cat "$tmp/err")"
[ "$(grep -c 'note: .*Greta plays every file at 25' "$tmp/err")" -eq 1 ] ||
  fail "the Greta fps note is not said once"
"$bin" apply "$fractional" -o "$tmp/x.fap" --dialect xface 2>"$tmp/err"
[ $? -eq 2 ] || fail "--dialect xface on 29.97 fps did not exit 2"
grep -q 'resample with --fps' "$tmp/err" || fail "no hint to resample: $(cat "$tmp/err")"
[ -e "$tmp/x.fap" ] && fail "a refused dialect wrote its output"
"$bin" apply "$fractional" -o "$tmp/x.fap" --dialect xface --fps 30 --backend cpu ||
  fail "--dialect xface --fps 30 exited $?"
header "$tmp/x.fap" | grep -Eq ' 30 [0-9]+$' || fail "not written at 30 fps: $(header "$tmp/x.fap")"
"$bin" sweep "$beg" -o "$tmp/gs" --dialect greta --fps 30 2>"$tmp/err"
[ $? -eq 2 ] || fail "--dialect greta at 30 fps did not exit 2"
[ -e "$tmp/gs" ] && fail "a refused sweep made its directory"

# --fps up and down on a real clip: 107 frames at 25 fps span 4.24 s.
"$bin" apply "$beg" -o "$tmp/up.fap" --fps 30 --backend cpu --preset free || fail "--fps 30 exited $?"
header "$tmp/up.fap" | grep -Eq ' 30 128$' || fail "--fps 30: $(header "$tmp/up.fap")"
"$bin" apply "$beg" -o "$tmp/down.fap" --fps 10 --backend cpu || fail "--fps 10 exited $?"
header "$tmp/down.fap" | grep -Eq ' 10 43$' || fail "--fps 10: $(header "$tmp/down.fap")"
"$bin" apply "$beg" -o "$tmp/bad.fap" --fps 0 2>"$tmp/err"
[ $? -eq 2 ] || fail "--fps 0 did not exit 2"
finish
