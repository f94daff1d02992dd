#!/usr/bin/env bash
# What a new user hits first: --version, the nearest name for an unknown command or option,
# directories for info, a directory of subfolders, counts and numbers in messages, plot labels
# and the envelope of many files.
# Usage: bash usability.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -u
bin=$1
xface=$2/xface
source "$(dirname "${BASH_SOURCE[0]}")/counting.bash"
expect() {  # expect DESCRIPTION STATUS PATTERN ARGS...: exit STATUS, stdout+stderr match PATTERN
  local what=$1 want=$2 pattern=$3
  shift 3
  "$bin" "$@" >"$tmp/out" 2>&1
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "$what: exit $rc, expected $want: $(cat "$tmp/out")"
  grep -Eq -- "$pattern" "$tmp/out" || fail "$what: output '$(cat "$tmp/out")' lacks '$pattern'"
}

expect "version" 0 '^facemote [0-9]+\.[0-9]+\.[0-9]+ \(commit [0-9a-f]{40}(-dirty)?\)$' --version
expect "unknown command" 2 "unknown command 'swep'; did you mean 'sweep'\?" swep a.fap -o x
expect "commands listed" 2 "^commands: .*apply.*sweep" swep
expect "unrelated command" 2 "unknown command 'zzzzzzzz'$" zzzzzzzz
expect "unknown option" 2 "facemote apply: unknown option '--spcae'; did you mean '--space'\?" \
  apply "$xface/beg.fap" -o "$tmp/o.fap" --spcae 1
expect "options listed" 2 'facemote apply --help' apply "$xface/beg.fap" -o "$tmp/o.fap" --spcae 1
expect "unknown option with =" 2 "unknown option '--tiem'; did you mean '--time'\?" \
  sweep "$xface/beg.fap" -o "$tmp/s" --tiem=1
[ -e "$tmp/o.fap" ] && fail "a refused apply wrote its output"

# info takes a directory like sweep: each .fap file in it, sorted.
"$bin" info "$xface" >"$tmp/info" 2>&1 || fail "info DIR exited $?"
[ "$(grep -c "^$xface/[a-z-]*\.fap\$" "$tmp/info")" -eq 6 ] || fail "info DIR: not 6 reports"
mkdir -p "$tmp/nested/a" "$tmp/nested/b"
cp "$xface/beg.fap" "$tmp/nested/a/"
expect "subfolders only" 2 "nested: contains no .fap files, only 2 subdirectories: .*not searched recursively.*, or --recursive$" \
  sweep "$tmp/nested" -o "$tmp/s"
expect "subfolders only, info" 2 "nested: contains no .fap files, only 2 subdirectories: .*\(DIR/\*/\)$" \
  info "$tmp/nested"
expect "empty directory" 2 "contains no \.fap files$" info "$tmp/nested/b"

# Counts agree with their nouns; numbers are short.
expect "one job" 0 "^sweep: 1 job, " sweep "$xface/beg.fap" -o "$tmp/one" --backend cpu
expect "two jobs" 0 "^sweep: 2 jobs, " sweep "$xface/beg.fap" -o "$tmp/two" --backend cpu \
  --space 0,1
expect "short number" 2 "--space: 0\.5 appears twice" sweep "$xface/beg.fap" -o "$tmp/x" \
  --space 0.5,0.5
expect "one clip" 0 "ranges of [0-9]+ FAPs from 1 clip$" ranges "$xface/beg.fap" -o "$tmp/r.json"

# plot: a label per file; the envelope keeps the page (legend) small for many files.
png_height() { od -An -tu1 -j20 -N4 "$1" | awk '{print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4}'; }
"$bin" synth -o "$tmp/many" --count 30 --frames 60 >/dev/null || fail "synth exited $?"
"$bin" plot "$xface/beg.fap" --fap open_jaw -o "$tmp/one.png" || fail "plot one exited $?"
"$bin" plot "$tmp"/many/*.fap --fap open_jaw -o "$tmp/env.png" || fail "plot many exited $?"
"$bin" plot "$tmp"/many/*.fap --fap open_jaw -o "$tmp/curves.png" --curves ||
  fail "plot --curves exited $?"
[ "$(png_height "$tmp/env.png")" -eq "$(png_height "$tmp/one.png")" ] ||
  fail "the envelope of 30 files is $(png_height "$tmp/env.png") px high, one file's plot $(png_height "$tmp/one.png")"
[ "$(png_height "$tmp/curves.png")" -gt "$(png_height "$tmp/env.png")" ] ||
  fail "30 curves' legend is no taller than the envelope's"
"$bin" plot "$xface/beg.fap" "$xface/joy.fap" --fap open_jaw -o "$tmp/env2.png" --envelope ||
  fail "plot --envelope exited $?"
cmp -s "$tmp/env2.png" "$tmp/one.png" && fail "--envelope drew the same as one curve"
"$bin" plot "$xface/beg.fap" "$xface/joy.fap" --fap open_jaw -o "$tmp/named.png" \
  --label input --label "joy, modified" || fail "plot --label exited $?"
"$bin" plot "$xface/beg.fap" "$xface/joy.fap" --fap open_jaw -o "$tmp/plain.png" ||
  fail "plot exited $?"
cmp -s "$tmp/named.png" "$tmp/plain.png" && fail "--label changed nothing in the legend"
expect "labels count" 2 "--label: given 1 time for 2 files" plot "$xface/beg.fap" \
  "$xface/joy.fap" --fap open_jaw -o "$tmp/bad.png" --label one
expect "envelope and curves" 2 "excludes" plot "$xface/beg.fap" --fap open_jaw \
  -o "$tmp/bad.png" --envelope --curves
[ -e "$tmp/bad.png" ] && fail "a refused plot wrote its output"

# compare: exit 0 for the same values, 1 with the differing FAPs listed, 2 for bad input.
expect "compare same" 0 "the same values and masks" compare "$xface/beg.fap" "$xface/beg.fap"
"$bin" apply "$xface/beg.fap" -o "$tmp/strong.fap" --weight 1 --backend cpu || fail "apply exited $?"
expect "compare differ" 1 "^3 open_jaw: max [0-9.]+ at frame [0-9]+, mean [0-9.e-]+, values differ on [0-9]+ frames: " \
  compare "$xface/beg.fap" "$tmp/strong.fap"
expect "compare missing" 2 "nothere.fap" compare "$xface/beg.fap" "$tmp/nothere.fap"
finish
