#!/usr/bin/env bash
# facemote augment as a user runs it, FAP format: clips x --count jobs named by set index, every
# manifest line names a complete file with its hash and the parameters it ran with (apply with
# them gives the same file), the same command gives the same files, the shared design gives
# every clip the same sets, --per-clip draws depend on the clip's name only, ranges bound or fix
# a parameter, and bad options are exit 2 naming the option with nothing written.
# Usage: augment.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
xface="$data/xface"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
command -v jq >/dev/null || fail "jq missing (scripts/setup.sh installs it)"
command -v xxhsum >/dev/null || fail "xxhsum missing (scripts/setup.sh installs xxhash)"

# Every line names a file under $1 that exists and whose xxh3-128 is the line's hash.
check_manifest() {
  local dir=$1 output hash
  while IFS=$'\t' read -r output hash; do
    [ -f "$dir/$output" ] || fail "manifest lists $output, which is missing"
    [ "xxh3-128:$(xxhsum -H2 <"$dir/$output" | cut -d' ' -f1)" = "$hash" ] \
      || fail "$output: hash differs from the manifest's $hash"
  done < <(jq -r '[.output, .hash] | @tsv' "$dir/manifest.jsonl")
}
# "output space weight time flow" per line, sorted by output.
params() { jq -r '[.output, .space, .weight, .time, .flow] | @tsv' "$1/manifest.jsonl" | sort; }
# The parameter sets of clip $2 in $1, by set name, without the clip's directory.
clip_params() { params "$1" | sed -n "s|^$2/||p"; }

# Two clips x 12 sets = 24 jobs, 24 files named 00..11 per clip, one summary line.
out="$tmp/aug"
"$bin" augment "$xface/beg.fap" "$xface/joy.fap" -o "$out" --count 12 --seed 7 --backend cpu \
  2>"$tmp/err" || fail "augment: $(cat "$tmp/err")"
[ "$(wc -l <"$out/manifest.jsonl")" -eq 24 ] || fail "expected 24 manifest lines"
[ "$(find "$out" -name '*.fap' -type f | wc -l)" -eq 24 ] || fail "expected 24 output files"
[ "$(cd "$out/beg" && ls | tr '\n' ' ')" = "00.fap 01.fap 02.fap 03.fap 04.fap 05.fap 06.fap 07.fap 08.fap 09.fap 10.fap 11.fap " ] \
  || fail "names: $(ls "$out/beg")"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "expected one summary line: $(cat "$tmp/err")"
grep -q "^augment: 24 jobs, [0-9]* samples, .* samples/s, backend cpu$" "$tmp/err" \
  || fail "summary line: $(cat "$tmp/err")"
check_manifest "$out"
[ "$(jq -r .job "$out/manifest.jsonl" | sort -n | tr '\n' ' ')" = "$(seq 0 23 | tr '\n' ' ')" ] \
  || fail "job ids"
# Distinct sets, every value in [-1, 1]: drawn, not a grid of zeros.
[ "$(clip_params "$out" beg | cut -f2- | sort -u | wc -l)" -eq 12 ] || fail "sets not distinct"
jq -e 'all(.space, .weight, .time, .flow; . >= -1 and . <= 1)' "$out/manifest.jsonl" >/dev/null \
  || fail "a parameter outside [-1, 1]"
# The shared design: both clips ran the same 12 sets, set by set.
[ "$(clip_params "$out" beg)" = "$(clip_params "$out" joy)" ] || fail "clips got different sets"
# The manifest's parameters are the job's: apply with them writes the same file.
while IFS=$'\t' read -r output s w t f; do
  "$bin" apply "$xface/${output%%/*}.fap" -o "$tmp/one.fap" --space="$s" --weight="$w" \
    --time="$t" --flow="$f"
  cmp -s "$tmp/one.fap" "$out/$output" || fail "$output differs from apply with $s $w $t $f"
done < <(params "$out" | sed -n '1p;7p;13p;24p')

# The same command, the same files (bit for bit), on the Vulkan backend too.
"$bin" augment "$xface/beg.fap" "$xface/joy.fap" -o "$tmp/again" --count 12 --seed 7 \
  --backend cpu 2>/dev/null
diff -r -x manifest.jsonl -x provenance.json "$out" "$tmp/again" >/dev/null || fail "a rerun wrote other files"
[ "$(params "$out")" = "$(params "$tmp/again")" ] || fail "a rerun drew other sets"
"$bin" augment "$xface/beg.fap" "$xface/joy.fap" -o "$tmp/vk" --count 12 --seed 7 \
  --backend vulkan 2>/dev/null || fail "vulkan augment"
[ "$(params "$out")" = "$(params "$tmp/vk")" ] || fail "the vulkan run drew other sets"
check_manifest "$tmp/vk"
# Another seed, other sets.
"$bin" augment "$xface/beg.fap" -o "$tmp/seed8" --count 12 --seed 8 --backend cpu 2>/dev/null
[ "$(clip_params "$out" beg)" != "$(clip_params "$tmp/seed8" beg)" ] || fail "seed ignored"

# --per-clip: a clip's sets depend on its name only, not on the other clips or their order.
"$bin" augment "$xface/beg.fap" "$xface/joy.fap" -o "$tmp/pc1" --count 5 --per-clip --design lhs \
  --backend cpu 2>/dev/null
"$bin" augment "$xface/fear.fap" "$xface/joy.fap" "$xface/beg.fap" -o "$tmp/pc2" --count 5 \
  --per-clip --design lhs --backend cpu 2>/dev/null
for clip in beg joy; do
  [ "$(clip_params "$tmp/pc1" $clip)" = "$(clip_params "$tmp/pc2" $clip)" ] \
    || fail "--per-clip: $clip's sets changed with the other clips"
  cmp -s "$tmp/pc1/$clip/3.fap" "$tmp/pc2/$clip/3.fap" || fail "--per-clip: $clip/3.fap changed"
done
[ "$(clip_params "$tmp/pc1" beg)" != "$(clip_params "$tmp/pc1" joy)" ] \
  || fail "--per-clip: two clips got the same sets"

# Ranges: a single value fixes a parameter, LO:HI bounds it.
"$bin" augment "$xface/beg.fap" -o "$tmp/ranges" --count 16 --design uniform --space 0.25 \
  --time=-0.5:0 --backend cpu 2>/dev/null
jq -e 'all(.space == 0.25 and .time >= -0.5 and .time <= 0 and .weight >= -1)' \
  --slurp "$tmp/ranges/manifest.jsonl" >/dev/null || fail "ranges not honoured"
[ "$(jq -r .time "$tmp/ranges/manifest.jsonl" | sort -u | wc -l)" -eq 16 ] || fail "time fixed"

# Bad options: exit 2 naming the option, and nothing written.
bad() {
  expect_exit 2 "$1" "$bin" augment "$xface/beg.fap" -o "$tmp/none" "${@:2}"
  [ -e "$tmp/none" ] && fail "a refused augment ($*) wrote $tmp/none"
  return 0
}
bad "--space: '0.5:-0.5' has LO greater than HI" --count 4 --space 0.5:-0.5
bad "--flow: '1.5' is outside \[-1, 1\]" --count 4 --flow 1.5
bad "--weight: 'abc' is not a number" --count 4 --weight abc
bad "--time: expected LO:HI or a single value, got '0:1:2'" --count 4 --time 0:1:2
bad "--count: expected an integer from 1 to 16777216, got '0'" --count 0
bad "--count: expected an integer from 1 to 16777216, got '16777217'" --count 16777217
bad "--seed: expected an integer from 0 to 18446744073709551615, got '-1'" --count 4 --seed=-1
bad "--design: expected sobol, lhs or uniform, got 'grid'" --count 4 --design grid
bad "--count is required" --seed 3
bad "unknown backend" --count 4 --backend abacus
cp "$xface/beg.fap" "$tmp/seventh.fap"
expect_exit 2 "--count: 7 clips x 16777216 sets is more than 100000000 jobs" "$bin" augment \
  "$xface" "$tmp/seventh.fap" -o "$tmp/none" --count 16777216
expect_exit 2 "already holds an augmentation" "$bin" augment "$xface/beg.fap" -o "$out" --count 2
echo "augment: ok"
