#!/usr/bin/env bash
# Shards: four `--shard K/4` runs writing into one directory at once, one of them killed and
# resumed meanwhile, then `dataset finish`, give bitwise the one-machine run (manifest order
# aside); finish refuses while a shard is missing; another split into the same directory is
# refused; `--shard auto` under a Kubernetes Indexed Job's JOB_COMPLETION_INDEX.
# Usage: shards.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
source "$(dirname "${BASH_SOURCE[0]}")/dataset.bash"

# The six clips and a crafted one of other length (29.97 fps, 100+ frames) x 7 x 9 sets.
clips=("$data/xface" "$data/dialects/decimal-values-2997fps.fap")
sweep=("$bin" sweep "${clips[@]}" --space -1:1:7 --time -1:1:9 --backend cpu --progress never)
# Every run writes to the same path ($out): provenance.json records the command line, -o too.
out="$tmp/run/out"
"${sweep[@]}" -o "$out" 2>"$tmp/err" || fail "one-machine sweep: $(cat "$tmp/err")"
jobs=$(wc -l <"$out/manifest.jsonl")
mv "$out" "$tmp/whole"

for k in 0 2; do "${sweep[@]}" -o "$out" --shard "$k/4" 2>"$tmp/err.$k" & done
"${sweep[@]}" -o "$out" --shard 1/4 2>/dev/null &
victim=$!
sleep 0.2
kill -9 "$victim" 2>/dev/null || true
wait 2>/dev/null
[ -f "$out/complete.json" ] && fail "a shard marked the run complete"
# What a shard killed while writing provenance.json leaves (the kill above hits it only at times):
# finish, once every shard is done, removes it.
: >"$out/.provenance.json.tmp-999999-0"
# Shard 3 has not run (and shard 1, killed, may not have made its manifest yet).
expect_exit 2 "manifest.[13]-of-4.jsonl: missing: shard [13] of 4 has not started" \
  "$bin" dataset finish "$out"
expect_exit 2 "holds a run split into 4 shards; this command runs 3" \
  "${sweep[@]}" -o "$out" --shard 0/3
expect_exit 2 "add --resume" "${sweep[@]}" -o "$out" --shard 0/4
"${sweep[@]}" -o "$out" --shard 3/4 2>"$tmp/err.3" || fail "shard 3: $(cat "$tmp/err.3")"
"${sweep[@]}" -o "$out" --shard 1/4 --resume 2>"$tmp/err.1" || fail "shard 1: $(cat "$tmp/err.1")"
for k in 0 1 2 3; do
  check_manifest "$out" strict "manifest.$k-of-4.jsonl"
  grep -q "^sweep: shard $k of 4: [0-9]* jobs" "$tmp/err.$k" \
    || fail "shard $k summary: $(cat "$tmp/err.$k")"
done
total=$(cat "$out"/manifest.*-of-4.jsonl | wc -l)
[ "$total" -eq "$jobs" ] || fail "the shards listed $total jobs, expected $jobs"
"$bin" dataset finish "$out" 2>"$tmp/err" || fail "finish: $(cat "$tmp/err")"
grep -q "complete: $jobs jobs from 4 shards" "$tmp/err" || fail "finish line: $(cat "$tmp/err")"
same_dataset "$tmp/whole" "$out" || fail "the sharded run differs from the one-machine run"
"$bin" dataset finish "$out" 2>/dev/null || fail "finish run again"
same_dataset "$tmp/whole" "$out" || fail "a second finish changed the directory"

# Kubernetes: JOB_COMPLETION_INDEX with --shards.
mv "$out" "$tmp/sharded"
for k in 0 1 2; do
  JOB_COMPLETION_INDEX=$k "${sweep[@]}" -o "$out" --shard auto --shards 3 2>/dev/null &
done
wait
"$bin" dataset finish "$out" 2>/dev/null || fail "finish of the Indexed Job's run"
same_dataset "$tmp/whole" "$out" || fail "the Indexed Job's run differs"
mv "$out" "$tmp/k8s"
expect_exit 2 "needs --shards N" env JOB_COMPLETION_INDEX=0 "${sweep[@]}" -o "$tmp/x" --shard auto
expect_exit 2 "neither SLURM_ARRAY_TASK_ID" env -u SLURM_ARRAY_TASK_ID "${sweep[@]}" -o "$tmp/x" \
  --shard auto
expect_exit 2 "does not exist" "${sweep[@]}" -o "$tmp/x" --shard 4/4
[ -e "$tmp/x" ] && fail "a refused shard created its directory"

# A damaged output is caught by finish, naming the manifest line.
victim=$(sed -n 's/.*"output":"\([^"]*\)".*/\1/p' "$tmp/k8s/manifest.jsonl" | sed -n 5p)
echo tampered >>"$tmp/k8s/$victim"
expect_exit 2 "manifest.jsonl:5: .*does not hold its hash" "$bin" dataset finish "$tmp/k8s"

# --format npy: the same four shards into one staging directory at once (shard 1 killed, then
# resumed; shard 3 late), finished, give bitwise the one-machine dataset; finish refuses while a
# shard is missing and when a job's rows do not hold their hash.
npy=("${sweep[@]}" --format npy)
"${npy[@]}" -o "$out" 2>"$tmp/err" || fail "one-machine dataset: $(cat "$tmp/err")"
mv "$out" "$tmp/whole.npy"
for k in 0 2; do "${npy[@]}" -o "$out" --shard "$k/4" 2>"$tmp/npy.$k" & done
"${npy[@]}" -o "$out" --shard 1/4 2>/dev/null &
victim=$!
sleep 0.1
kill -9 "$victim" 2>/dev/null || true
wait 2>/dev/null
[ -f "$out/dataset.json" ] && fail "an npy shard put the dataset in place"
expect_exit 2 "manifest.[13]-of-4.jsonl: missing: shard [13] of 4 has not started" \
  "$bin" dataset finish "$out"
"${npy[@]}" -o "$out" --shard 3/4 2>"$tmp/npy.3" || fail "npy shard 3: $(cat "$tmp/npy.3")"
"${npy[@]}" -o "$out" --shard 1/4 --resume 2>"$tmp/npy.1" || fail "npy shard 1: $(cat "$tmp/npy.1")"
for k in 0 1 2 3; do
  grep -q "^sweep: shard $k of 4: [0-9]* jobs" "$tmp/npy.$k" || fail "npy shard $k: $(cat "$tmp/npy.$k")"
done
staged="$out/.dataset-staging"
[ "$(cat "$staged"/manifest.*-of-4.jsonl | wc -l)" -eq "$jobs" ] || fail "the npy shards' journals"
# One job's rows changed (a byte of outputs.npy past its header): finish names it and marks
# nothing.
cp "$staged/outputs.npy" "$tmp/outputs.npy"
printf '\x7f\x7f\x7f\x7f' | dd of="$staged/outputs.npy" bs=1 seek=5000 conv=notrunc status=none
expect_exit 2 "manifest.0-of-4.jsonl:[0-9]*: job [0-9]*: its rows of .*outputs.npy do not hold its hash" \
  "$bin" dataset finish "$out"
[ -f "$out/dataset.json" ] && fail "a failed finish put the dataset in place"
cat "$tmp/outputs.npy" >"$staged/outputs.npy"
"$bin" dataset finish "$out" 2>"$tmp/err" || fail "npy finish: $(cat "$tmp/err")"
grep -q "complete: $jobs jobs from 4 shards" "$tmp/err" || fail "npy finish line: $(cat "$tmp/err")"
same_dataset "$tmp/whole.npy" "$out" || fail "the sharded dataset differs from the one-machine one"
"$bin" dataset finish "$out" 2>/dev/null || fail "npy finish run again"
same_dataset "$tmp/whole.npy" "$out" || fail "a second npy finish changed the dataset"
echo "shards.sh: ok ($jobs jobs)"
