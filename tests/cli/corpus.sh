#!/usr/bin/env bash
# Corpora: --recursive takes a nested tree, keeping each clip's relative path in its output
# names, without following a linked directory or reading an earlier run's outputs; --skip-bad
# runs the good clips and lists each bad one with its file:line reason on stderr and in
# DIR/skipped.txt; without it a bad clip is exit 2 before anything is written.
# Usage: corpus.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
source "$(dirname "${BASH_SOURCE[0]}")/dataset.bash"

corpus="$tmp/corpus"
mkdir -p "$corpus/actors/a" "$corpus/actors/b" "$corpus/bad"
cp "$data/xface/beg.fap" "$corpus/actors/a/"
cp "$data/xface/joy.fap" "$corpus/actors/b/"
cp "$data/xface/anger.fap" "$corpus/top.fap"
ln -s "$data/xface" "$corpus/actors/linked"
head -c 300 "$data/xface/fear.fap" >"$corpus/bad/cut.fap"
printf '2.1 x 25 1\nnot a mask line\n' >"$corpus/bad/garbage.fap"

sweep=("$bin" sweep "$corpus" --recursive --time -1,1 --backend cpu --progress never)
expect_exit 2 "$corpus/bad/cut.fap:" "${sweep[@]}" -o "$tmp/strict"
[ -e "$tmp/strict" ] && fail "a bad clip without --skip-bad created the output directory"

"${sweep[@]}" -o "$corpus/out" --skip-bad 2>"$tmp/err" || fail "--skip-bad: $(cat "$tmp/err")"
grep -q "^sweep: skipped 2 bad clips (listed in $corpus/out/skipped.txt):" "$tmp/err" \
  || fail "skip summary: $(cat "$tmp/err")"
grep -q "^  $corpus/bad/garbage.fap:2: " "$tmp/err" || fail "garbage.fap's reason: $(cat "$tmp/err")"
[ "$(wc -l <"$corpus/out/skipped.txt")" -eq 2 ] || fail "skipped.txt: $(cat "$corpus/out/skipped.txt")"
grep -q "^$corpus/bad/cut.fap:[0-9]*: " "$corpus/out/skipped.txt" || fail "cut.fap in skipped.txt"
for clip in actors/a/beg actors/b/joy top; do
  for t in -1.00 +1.00; do
    [ -f "$corpus/out/$clip/s+0.00_w+0.00_t${t}_f+0.00.fap" ] || fail "missing $clip t$t"
  done
done
[ "$(wc -l <"$corpus/out/manifest.jsonl")" -eq 6 ] || fail "expected 6 jobs (3 good clips x 2)"
check_manifest "$corpus/out"
# The same outputs as the clips swept one by one (names aside).
"$bin" sweep "$corpus/actors/a/beg.fap" --time -1,1 --backend cpu -o "$tmp/beg" 2>/dev/null
cmp -s "$tmp/beg/beg/s+0.00_w+0.00_t+1.00_f+0.00.fap" \
  "$corpus/out/actors/a/beg/s+0.00_w+0.00_t+1.00_f+0.00.fap" || fail "nested output differs"

# A second sweep of the corpus does not read the first one's outputs (out holds run.json).
"${sweep[@]}" -o "$tmp/again" --skip-bad 2>/dev/null || fail "second corpus sweep"
[ "$(wc -l <"$tmp/again/manifest.jsonl")" -eq 6 ] || fail "the earlier run's outputs were read"
# Without --recursive, only the top level's clips.
"$bin" sweep "$corpus" --backend cpu -o "$tmp/flat" 2>/dev/null || fail "flat sweep"
[ "$(ls "$tmp/flat" | grep -v -e manifest -e run.json -e complete.json -e provenance.json)" = top ] \
  || fail "flat sweep: $(ls "$tmp/flat")"
# Every clip bad: exit 2, nothing written.
expect_exit 2 "every clip is bad" "$bin" sweep "$corpus/bad" --recursive --skip-bad --backend cpu \
  -o "$tmp/none"
[ -e "$tmp/none" ] && fail "a run with no good clip created its directory"
echo "corpus.sh: ok"
