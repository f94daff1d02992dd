#!/usr/bin/env bash
# --resume: one sweep killed with SIGKILL at 24 random moments (the first while it starts, the
# others while each resume checks, cleans and runs), resumed after each, ends bitwise the same
# as an uninterrupted run (manifest line order aside), in both formats (FAP files; a NumPy
# dataset); a resume with other jobs or options (--dialect, --fps, --masks among them) is refused
# naming what differs; a resume of a complete run does nothing; without --resume a started
# directory is refused.
# Usage: resume.sh FACEMOTE_BINARY SHARED_DATA_DIR
# RESUME_KILLS (default 24) kills per format: the ASan pass sets 6 (tests/CMakeLists.txt), still
# a kill while starting, two within the first tenth of a resume (the 2nd and 5th runs: while it
# checks) and three anywhere in one.
set -euo pipefail
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
source "$(dirname "${BASH_SOURCE[0]}")/dataset.bash"

# Six clips x 7 x 6 x 5 sets = 1,260 jobs: five batches of 256, about a second on the CPU.
sweep=("$bin" sweep "$data/xface" --space -1:1:7 --time -1:1:6 --flow -1:1:5 --backend cpu
  --progress never)
total_jobs=1260
# The runs write to the same path ($out): provenance.json records the command line, -o DIR too.
out="$tmp/run/out"
kills_per_format=${RESUME_KILLS:-24}
seed=${RESUME_SEED:-$RANDOM}
RANDOM=$seed
echo "resume.sh: kill delays seeded with $seed (RESUME_SEED=$seed to repeat)"

# The jobs listed so far: the manifest (FAP) or the staged journal (NumPy).
listed_jobs() {
  { cat "$out"/manifest*.jsonl "$out"/.dataset-staging/manifest*.jsonl 2>/dev/null || true; } | wc -l
}

# kill_cycles KILLS COMPLETE_FILE COMMAND...: runs COMMAND -o $out once uninterrupted (kept in
# $tmp/whole), then kills it with SIGKILL at KILLS random moments (the first while it starts, the
# others while each resume checks, cleans and runs), resuming after each, and checks that the
# final resume ends bitwise the same as the uninterrupted run. COMPLETE_FILE marks a finished run.
kill_cycles() {
  local want=$1 complete=$2; shift 2
  local started whole_ms kills=0 resumes=0 attempt args left_ms pid delay
  rm -rf "$out" "$tmp/whole"
  started=$(date +%s%N)
  "$@" -o "$out" 2>"$tmp/err" || fail "uninterrupted run: $(cat "$tmp/err")"
  # The kill moments scale with this machine's speed: a random point of the time the jobs still
  # to run would take, so a fast machine does not finish before the kill.
  whole_ms=$(( ($(date +%s%N) - started) / 1000000 ))
  mv "$out" "$tmp/whole"
  [ -f "$tmp/whole/$complete" ] || fail "an uninterrupted run has no $complete"
  for attempt in $(seq 60); do
    [ "$kills" -ge "$want" ] && break
    # A run that beat its kill is complete: start again from nothing, so every kill hits work.
    [ -f "$out/$complete" ] && rm -rf "$out"
    args=(); [ "$attempt" -gt 1 ] && args=(--resume)
    left_ms=$(( whole_ms * (total_jobs - $(listed_jobs)) / total_jobs ))
    [ "$left_ms" -ge 10 ] || left_ms=10
    "$@" -o "$out" "${args[@]}" 2>>"$tmp/log" &
    pid=$!
    # Every third kill, from the second on, within the first tenth (while a resume checks
    # hashes), the others anywhere in the time the remaining jobs take: both kinds from 3 kills on.
    if [ $((attempt % 3)) -eq 2 ]; then delay=$((RANDOM % (left_ms / 10 + 1))); else delay=$((RANDOM % left_ms)); fi
    sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
    if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
    wait "$pid" 2>/dev/null || true
    [ "$attempt" -gt 1 ] && resumes=$((resumes + 1))
    # Between kills, the manifest lists only complete files with their hashes (a cut last line
    # aside).
    [ -f "$out/manifest.jsonl" ] && check_manifest "$out" tolerate-cut-tail
  done
  [ "$kills" -ge $((want - 4)) ] || fail "only $kills of the runs were killed (they finished first); seed $seed"
  "$@" -o "$out" --resume 2>"$tmp/err" || fail "final resume: $(cat "$tmp/err"); seed $seed"
  grep -q ": resuming: [0-9]* jobs kept\|is complete; nothing to do" "$tmp/err" \
    || fail "resume line: $(cat "$tmp/err")"
  same_dataset "$tmp/whole" "$out" || fail "the resumed directory differs from the uninterrupted run; seed $seed"
  echo "resume.sh: $kills kills, $resumes resumes killed, then the final resume matched ($*)"
}

# The NumPy dataset of the same jobs: killed and resumed in its staging directory, it lands
# whole and bitwise the uninterrupted dataset, its staging gone.
kill_cycles "$kills_per_format" dataset.json "${sweep[@]}" --format npy
[ -e "$out/.dataset-staging" ] && fail "the finished dataset kept its staging directory"
[ "$(ls -A "$out" | wc -l)" -eq 12 ] || fail "the dataset holds $(ls -A "$out")"
# Resumed when complete: nothing changes; with other jobs, or without --resume, refused.
snapshot "$out" >"$tmp/before"
"${sweep[@]}" --format npy -o "$out" --resume 2>"$tmp/err" || fail "resume of a dataset: $(cat "$tmp/err")"
grep -q "is complete; nothing to do" "$tmp/err" || fail "complete resume: $(cat "$tmp/err")"
expect_exit 2 'dataset.json: holds another dataset than this command makes: .*design.lists.weight: null there, "0.5" now' \
  "${sweep[@]}" --format npy -o "$out" --resume --weight 0.5
expect_exit 2 "already holds a dataset" "${sweep[@]}" --format npy -o "$out"
snapshot "$out" | cmp -s - "$tmp/before" || fail "resuming a complete dataset changed it"
mv "$out" "$tmp/npy"
# A staged dataset (one shard of two has run) refuses a resume, or another shard, with other
# options, naming them, and changes nothing.
"${sweep[@]}" --format npy -o "$tmp/staged" --shard 0/2 2>"$tmp/err" || fail "shard: $(cat "$tmp/err")"
snapshot "$tmp/staged" >"$tmp/before"
expect_exit 2 'staging/run.json: records a different run than this command: .*options.dialect: "mpeg4" there, "xface" now' \
  "${sweep[@]}" --format npy -o "$tmp/staged" --shard 0/2 --resume --dialect xface
expect_exit 2 'options.masks: "widen" there, "keep" now' \
  "${sweep[@]}" --format npy -o "$tmp/staged" --shard 1/2 --masks keep
expect_exit 2 "add --resume" "${sweep[@]}" --format npy -o "$tmp/staged" --shard 0/2
expect_exit 2 "holds a NumPy dataset (.dataset-staging)" "${sweep[@]}" -o "$tmp/staged" --resume
snapshot "$tmp/staged" | cmp -s - "$tmp/before" || fail "a refused shard changed the staging"
kill_cycles "$kills_per_format" complete.json "${sweep[@]}"

# A complete run resumed: nothing runs, nothing changes.
snapshot "$out" >"$tmp/before"
"${sweep[@]}" -o "$out" --resume 2>"$tmp/err" || fail "resume of a complete run: $(cat "$tmp/err")"
grep -q "is complete; nothing to do" "$tmp/err" || fail "complete resume: $(cat "$tmp/err")"
snapshot "$out" | cmp -s - "$tmp/before" || fail "resuming a complete run changed it"

# Started directories: refused without --resume; refused with other jobs or options, naming
# what differs, before anything changes.
"${sweep[@]}" -o "$tmp/part" 2>/dev/null &
pid=$!
# Killed once its manifest exists (a slow build, ASan, may take seconds to get there).
for _ in $(seq 600); do [ -s "$tmp/part/manifest.jsonl" ] && break; sleep 0.01; done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
snapshot "$tmp/part" >"$tmp/before"
expect_exit 2 "already holds" "${sweep[@]}" -o "$tmp/part"
expect_exit 2 'run.json: records a different run than this command: job_list: .*design.lists.weight: null there, "0.5" now' \
  "${sweep[@]}" -o "$tmp/part" --resume --weight 0.5
expect_exit 2 'clips: ' "$bin" sweep "$data/xface/beg.fap" -o "$tmp/part" --space -1:1:7 \
  --time -1:1:6 --flow -1:1:5 --backend cpu --resume
expect_exit 2 'backend: "cpu" there, "vulkan" now' "$bin" sweep "$data/xface" --space -1:1:7 \
  --time -1:1:6 --flow -1:1:5 --backend vulkan --progress never -o "$tmp/part" --resume
# The options that change the FAP files besides the model: how they are written, resampled,
# masked.
expect_exit 2 'options.dialect: "mpeg4" there, "xface" now' "${sweep[@]}" -o "$tmp/part" --resume \
  --dialect xface
expect_exit 2 'options.fps: null there, 30' "${sweep[@]}" -o "$tmp/part" --resume --fps 30
expect_exit 2 'options.masks: "widen" there, "keep" now' "${sweep[@]}" -o "$tmp/part" --resume \
  --masks keep
snapshot "$tmp/part" | cmp -s - "$tmp/before" || fail "a refused resume changed the directory"

# A manifest edited by hand is refused with its file and line.
sed -i '1s/"job":[0-9]*/"job":99999/' "$tmp/part/manifest.jsonl" 2>/dev/null || true
if [ -s "$tmp/part/manifest.jsonl" ]; then
  expect_exit 2 "manifest.jsonl:1: \"job\" must be an integer from 0 to 1259" \
    "${sweep[@]}" -o "$tmp/part" --resume
fi
echo "resume.sh: ok"
