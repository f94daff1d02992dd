#!/usr/bin/env bash
# facemote plot: valid PNG and SVG files; bad FAP names, extensions and inputs exit 2 and leave no
# file behind (an existing plot stays as it was).
# Usage: bash plot.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -u
bin=$1
xface=$2/xface
source "$(dirname "${BASH_SOURCE[0]}")/counting.bash"
faps=open_jaw,raise_l_cornerlip,close_t_l_eyelid

"$bin" plot "$xface/beg.fap" "$xface/joy.fap" --fap "$faps" -o "$tmp/p.png" ||
  fail "png plot exited $?"
[ "$(head -c 8 "$tmp/p.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] ||
  fail "p.png lacks the PNG signature"
"$bin" plot "$xface/beg.fap" --fap 3,19 -o "$tmp/p.svg" --title "beg" || fail "svg plot exited $?"
head -c 5 "$tmp/p.svg" | grep -q '^<?xml' || fail "p.svg does not start with <?xml"
grep -q '<svg' "$tmp/p.svg" || fail "p.svg has no <svg element"
grep -q '</svg>' "$tmp/p.svg" || fail "p.svg is not finished"

"$bin" synth -o "$tmp/synth" --count 2 --frames 100 >/dev/null || fail "synth exited $?"
"$bin" plot "$tmp"/synth/*.fap --fap head_yaw,stretch_l_cornerlip_o -o "$tmp/synth.png" ||
  fail "plot of generated clips exited $?"

cp "$tmp/p.png" "$tmp/before.png"
expect_refused() {  # expect_refused DESCRIPTION MESSAGE_PATTERN OUTPUT ARGS...
  local what=$1 pattern=$2 out=$3
  shift 3
  "$bin" plot "$@" -o "$out" >/dev/null 2>"$tmp/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc, expected 2"
  grep -Eq -- "$pattern" "$tmp/err" || fail "$what: message '$(cat "$tmp/err")' lacks '$pattern'"
}
expect_refused "unknown FAP" "'open_jawz'.*facemote info" "$tmp/q.png" "$xface/beg.fap" --fap open_jawz
expect_refused "viseme" "'1'" "$tmp/q.png" "$xface/beg.fap" --fap 1
expect_refused "extension" "\.svg or \.png" "$tmp/q.jpg" "$xface/beg.fap" --fap open_jaw
expect_refused "missing input" "nothere.fap" "$tmp/q.png" "$tmp/nothere.fap" --fap open_jaw
printf '2.1 bad 25 1\n0 0 1\n' >"$tmp/bad.fap"
expect_refused "malformed input" "bad.fap:" "$tmp/p.png" "$tmp/bad.fap" --fap open_jaw
cmp -s "$tmp/p.png" "$tmp/before.png" || fail "a failed plot changed an existing file"
"$bin" plot "$xface/beg.fap" -o "$tmp/q.png" >/dev/null 2>&1
[ $? -eq 2 ] || fail "no --fap: expected exit 2"

leftover=$(ls -A "$tmp" | grep -Ev '^(p\.png|p\.svg|before\.png|synth\.png|synth|bad\.fap|err)$')
[ -z "$leftover" ] || fail "unexpected files left: $leftover"

finish
