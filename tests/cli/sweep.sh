#!/usr/bin/env bash
# facemote sweep as a user runs it: job count = clips x product of the lists, every manifest
# line names a complete file with its hash, neutral outputs are the input re-formatted, directory
# arguments, shared stems, a failure mid-run (an unwritable output, a lost device) keeps the
# finished outputs (exit 1), and bad input is refused before anything is written (exit 2).
# Usage: sweep.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
xface="$data/xface"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
command -v xxhsum >/dev/null || fail "xxhsum missing (scripts/setup.sh installs xxhash)"

field() { sed -n "s/.*\"$1\":\"\([^\"]*\)\".*/\1/p" <<<"$2"; }

# Every line names a file under $1 that exists and whose xxh3-128 is the line's hash.
check_manifest() {
  local dir=$1 line output hash
  while IFS= read -r line; do
    output=$(field output "$line")
    hash=$(field hash "$line")
    [ -f "$dir/$output" ] || fail "manifest lists $output, which is missing"
    [ "xxh3-128:$(xxhsum -H2 <"$dir/$output" | cut -d' ' -f1)" = "$hash" ] \
      || fail "$output: hash differs from the manifest's $hash"
  done <"$dir/manifest.jsonl"
}

# Two clips x (space 0,1) x (time -1,0,1) = 12 jobs, 12 files, 12 lines, one stderr line.
out="$tmp/grid"
"$bin" sweep "$xface/beg.fap" "$xface/joy.fap" -o "$out" --space 0,1 --time -1:1:3 \
  --backend cpu 2>"$tmp/err" || fail "grid sweep: $(cat "$tmp/err")"
[ "$(wc -l <"$out/manifest.jsonl")" -eq 12 ] || fail "expected 12 manifest lines"
[ "$(find "$out" -name '*.fap' -type f | wc -l)" -eq 12 ] || fail "expected 12 output files"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "expected one progress line: $(cat "$tmp/err")"
grep -q "^sweep: 12 jobs, 65790 samples, .* samples/s, backend cpu$" "$tmp/err" \
  || fail "progress line: $(cat "$tmp/err")"
check_manifest "$out"
[ "$(grep -o '"job":[0-9]*' "$out/manifest.jsonl" | sort -u | wc -l)" -eq 12 ] || fail "job ids"
grep -q '"clip":"'"$xface"'/joy.fap","space":1.0,"weight":0.0,"time":-1.0,"flow":0.0,"output":"joy/s+1.00_w+0.00_t-1.00_f+0.00.fap","hash":"xxh3-128:[0-9a-f]\{32\}","frames":108,"backend":"cpu"}' \
  "$out/manifest.jsonl" || fail "manifest line schema: $(head -1 "$out/manifest.jsonl")"

# Neutral outputs are the input re-formatted, as apply --preset neutral writes it.
for clip in beg joy; do
  "$bin" apply "$xface/$clip.fap" -o "$tmp/$clip.neutral.fap" --preset neutral
  cmp -s "$out/$clip/s+0.00_w+0.00_t+0.00_f+0.00.fap" "$tmp/$clip.neutral.fap" \
    || fail "neutral sweep output of $clip is not the input re-formatted"
done
cmp -s "$out/beg/s+0.00_w+0.00_t+1.00_f+0.00.fap" "$tmp/beg.neutral.fap" && fail "quick = neutral"

# Presets alone; a directory argument gives its .fap files (6 clips); stems shared by two
# clips get ~1, ~2.
"$bin" sweep "$xface" -o "$tmp/dir" --preset free,neutral --backend cpu 2>/dev/null
[ "$(wc -l <"$tmp/dir/manifest.jsonl")" -eq 12 ] || fail "directory sweep: expected 12 jobs"
[ "$(cd "$tmp/dir" && ls -d */ | tr -d / | tr '\n' ' ')" = "anger beg disgust fear happy-for joy " ] \
  || fail "directory sweep clips: $(ls "$tmp/dir")"
[ -f "$tmp/dir/fear/s+0.00_w+0.00_t+0.00_f-1.00.fap" ] || fail "free output of fear"
check_manifest "$tmp/dir"
mkdir -p "$tmp/a" "$tmp/b"
cp "$xface/beg.fap" "$tmp/a/"
cp "$xface/joy.fap" "$tmp/b/beg.fap"
"$bin" sweep "$tmp/a/beg.fap" "$tmp/b" -o "$tmp/stems" --backend cpu 2>/dev/null
[ -f "$tmp/stems/beg~1/s+0.00_w+0.00_t+0.00_f+0.00.fap" ] || fail "stem beg~1"
[ -f "$tmp/stems/beg~2/s+0.00_w+0.00_t+0.00_f+0.00.fap" ] || fail "stem beg~2"
check_manifest "$tmp/stems"

# A failure mid-run: job 1's output path is a directory. Job 0 stays, listed and valid; no
# partial or temporary file; exit 1 naming how many finished and where they are listed.
out="$tmp/broken"
mkdir -p "$out/beg/s+0.00_w+0.00_t+0.00_f+0.00.fap"
expect_exit 1 "1 of 3 jobs finished, listed in $out/manifest.jsonl" \
  "$bin" sweep "$xface/beg.fap" -o "$out" --time -1:1:3 --backend cpu
[ "$(wc -l <"$out/manifest.jsonl")" -eq 1 ] || fail "failed sweep: expected 1 manifest line"
grep -q '"output":"beg/s+0.00_w+0.00_t-1.00_f+0.00.fap"' "$out/manifest.jsonl" || fail "job 0"
check_manifest "$out"
[ -z "$(find "$out" -name '.*tmp*')" ] || fail "temporary files left: $(find "$out" -name '.*tmp*')"
[ -e "$out/beg/s+0.00_w+0.00_t+1.00_f+0.00.fap" ] && fail "a job after the failure was written"
# ... and that directory, holding a manifest, is not swept into again.
expect_exit 2 "already holds a sweep" "$bin" sweep "$xface/beg.fap" -o "$out" --backend cpu

# The device lost mid-run (injected: docs/vulkan.md, "Faults"). Allocations of 64 KiB or more
# fail, so the backend retries with chunks of a job or two, and the device is lost at the third
# submission. What finished before (the 2 neutral jobs, and the first two chunks' jobs) stays:
# listed, hashed and identical to an uninjected run's files; DIR holds nothing else, no temporary
# file either; exit 1 naming the count and the manifest.
grid=("$xface/beg.fap" "$xface/joy.fap" --space "0,1" --time -1:1:3 --backend vulkan)
"$bin" sweep "${grid[@]}" -o "$tmp/clean" 2>/dev/null || fail "uninjected vulkan sweep"
out="$tmp/lost"
expect_exit 1 "of 12 jobs finished, listed in $out/manifest.jsonl: the Vulkan device .* was lost" \
  env FACEMOTE_INJECT_FAULT=allocations-fail-from:65536,device-lost-at-submission:3 \
  "$bin" sweep "${grid[@]}" -o "$out" --validate
finished=$(sed -n 's/.*sweep stopped: \([0-9]*\) of 12 jobs.*/\1/p' "$tmp/err")
[ "$(wc -l <"$out/manifest.jsonl")" -eq "$finished" ] || fail "the count differs from the manifest"
((finished > 2 && finished < 12)) || fail "lost device: $finished jobs finished"
check_manifest "$out"
listed=$(sed -n 's/.*"output":"\([^"]*\)".*/\1/p' "$out/manifest.jsonl" | sort)
present=$(cd "$out" && find . -type f ! -name manifest.jsonl ! -name provenance.json ! -name run.json | sed 's|^\./||' | sort)
[ "$present" = "$listed" ] || fail "DIR holds files the manifest does not list: $present"
for file in $listed; do
  cmp -s "$out/$file" "$tmp/clean/$file" || fail "$file differs from the uninjected run's"
done

# Bad input: exit 2, and nothing written (the output directory is not even created).
printf 'not a fap file\n' >"$tmp/bad.fap"
for args in "$tmp/bad.fap" "$xface/beg.fap $tmp/bad.fap" "$tmp/missing.fap" "$tmp/a $tmp/a/beg.fap"; do
  # shellcheck disable=SC2086
  expect_exit 2 "" "$bin" sweep $args -o "$tmp/none" --backend cpu
  [ -e "$tmp/none" ] && fail "a refused sweep ($args) wrote $tmp/none"
done
mkdir "$tmp/empty"
expect_exit 2 "contains no .fap files" "$bin" sweep "$tmp/empty" -o "$tmp/none"
expect_exit 2 "--weight: '2' is outside \[-1, 1\]" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --weight 2
expect_exit 2 "--flow: the count in '0:1:0'" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --flow 0:1:0
expect_exit 2 "--space: 'x' is not a number" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --space 0,x
expect_exit 2 "--space: '1e-400' underflows" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" \
  --space 0,1e-400
expect_exit 2 "--flow: '+-0.5' is not a number" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" \
  --flow=+-0.5:1:3
expect_exit 2 "--time: expected a,b,c or start:stop:count" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --time 0:1
expect_exit 2 "appears twice" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --time 0.5,0.5
expect_exit 2 "--preset neutral repeats" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --preset neutral --space 0,1
expect_exit 2 "unknown preset" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --preset angry
expect_exit 2 "unknown backend" "$bin" sweep "$xface/beg.fap" -o "$tmp/none" --backend abacus
[ -e "$tmp/none" ] && fail "a refused sweep wrote $tmp/none"
# Never into a directory holding an input (an output could replace it).
mkdir "$tmp/in"
cp "$xface/beg.fap" "$tmp/in/"
before=$(cksum <"$tmp/in/beg.fap")
expect_exit 2 "inside the output directory" "$bin" sweep "$tmp/in/beg.fap" -o "$tmp/in"
expect_exit 2 "inside the output directory" "$bin" sweep "$tmp/in/beg.fap" -o "$tmp/in/."
[ "$(cksum <"$tmp/in/beg.fap")" = "$before" ] || fail "input changed"
[ -e "$tmp/in/manifest.jsonl" ] && fail "a refused sweep wrote a manifest"

# One small run with the default backend: complete, listed, hashed, one progress line last.
"$bin" sweep "$xface/beg.fap" -o "$tmp/default" --preset indirect-sustained,direct-strong \
  2>"$tmp/err" || fail "default backend: $(cat "$tmp/err")"
[ "$(wc -l <"$tmp/default/manifest.jsonl")" -eq 2 ] || fail "default backend: expected 2 jobs"
tail -1 "$tmp/err" | grep -q "^sweep: 2 jobs, " || fail "default backend stderr: $(cat "$tmp/err")"
check_manifest "$tmp/default"
echo "sweep: ok"
