#!/usr/bin/env bash
# --threads: FAP outputs formatted, hashed and written on many threads are the one-thread run's
# bit for bit (files, manifest and its line order, run.json); the manifest lists exactly the
# files in place and their hashes under many jobs; a worker's failure stops the run with the
# one-thread run's error, exit code and finished count, leaving no temporaries; a bad count is
# refused (exit 2).
# Usage: threads.sh FACEMOTE_BINARY SHARED_DATA_DIR
# THREADS_STEPS (default 20) values of Space and of Time in the thread-count grid: the ASan pass
# sets 10 (tests/CMakeLists.txt), 600 jobs in 3 batches, so still several batches in flight.
set -euo pipefail
bin=$(realpath "$1")
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
command -v xxhsum >/dev/null || fail "xxhsum missing (scripts/setup.sh installs xxhash)"
command -v jq >/dev/null || fail "jq missing (scripts/setup.sh installs it)"
cd "$tmp"

# Every line's file exists with the line's hash, every file is listed, one line per job.
check_consistent() {
  local dir=$1 jobs=$2
  jq -r -R 'fromjson | "\(.hash | ltrimstr("xxh3-128:"))  \(.output)"' <"$dir/manifest.jsonl" \
    >listed || fail "$dir/manifest.jsonl: not valid JSON lines"
  [ "$(wc -l <listed)" -eq "$jobs" ] || fail "$dir: $(wc -l <listed) lines, expected $jobs"
  (cd "$dir" && cut -d' ' -f3 ../listed | xargs xxhsum -H2 --) >hashed || fail "$dir: a file is missing"
  cmp -s listed hashed || fail "$dir: a hash differs from the manifest's"
  [ "$(cd "$dir" && find . -name '*.fap' | sed 's|^\./||' | sort)" = "$(cut -d' ' -f3 listed | sort)" ] \
    || fail "$dir: files and manifest differ"
  [ -z "$(find "$dir" -name '.*.tmp-*')" ] || fail "$dir: temporaries left: $(find "$dir" -name '.*.tmp-*' | head -3)"
}

# 6 clips x 400 sets = 2,400 jobs (9 batches): one thread, eight, and the default (every core).
steps=${THREADS_STEPS:-20}
grid=("$data/xface" --space "-1:1:$steps" --time "-1:1:$steps" --backend cpu)
for threads in 1 8 0; do
  "$bin" sweep "${grid[@]}" -o "t$threads" --threads "$threads" 2>err || fail "--threads $threads: $(cat err)"
  check_consistent "t$threads" $((6 * steps * steps))
done
for threads in 8 0; do
  diff -r -x provenance.json "t1" "t$threads" >/dev/null || fail "--threads $threads: outputs differ from one thread's"
  cmp -s t1/manifest.jsonl "t$threads/manifest.jsonl" || fail "--threads $threads: manifest order differs"
done

# augment: the same on the Vulkan backend, whose outputs come in any order (compared sorted).
aug=("$data/xface/beg.fap" "$data/xface/joy.fap" --count 300 --seed 3)
"$bin" augment "${aug[@]}" -o a1 --threads 1 2>err || fail "augment --threads 1: $(cat err)"
"$bin" augment "${aug[@]}" -o a4 --threads 4 2>err || fail "augment --threads 4: $(cat err)"
check_consistent a4 600
diff -r -x provenance.json -x manifest.jsonl a1 a4 >/dev/null || fail "augment: outputs differ"
cmp -s <(sort a1/manifest.jsonl) <(sort a4/manifest.jsonl) || fail "augment: manifests differ"

# A worker's failure: under a 200 KiB file size limit, a.fap's 400 outputs (10 frames) fit and
# b.fap's first (1,000 frames) does not; every thread count stops there with the same report.
"$bin" synth -o small --count 1 --frames 10 >/dev/null
"$bin" synth -o large --count 1 --frames 1000 >/dev/null
mkdir clips && mv small/synth_000.fap clips/a.fap && mv large/synth_000.fap clips/b.fap
for threads in 1 8; do
  rc=0
  (trap '' XFSZ && ulimit -f 200 &&
    exec "$bin" sweep clips --space -1:1:20 --time -1:1:20 --backend cpu -o "f$threads" --threads "$threads") \
    2>"err$threads" || rc=$?
  [ "$rc" -eq 1 ] || fail "--threads $threads, file size limit: exit $rc: $(cat "err$threads")"
  grep -q "error: sweep stopped: 400 of 800 jobs finished, listed in f$threads/manifest.jsonl: f$threads/b/.*: cannot write temporary file: File too large" \
    "err$threads" || fail "--threads $threads, file size limit: $(cat "err$threads")"
  check_consistent "f$threads" 400
done
diff -r -x provenance.json f1 f8 >/dev/null || fail "file size limit: the kept outputs differ"

# Clips are read on every thread but kept in order: the bad ones of a mixed corpus are skipped
# and listed, and without --skip-bad the first bad one is the error, as with one thread.
mkdir mixed
for name in beg joy fear; do cp "$data/xface/$name.fap" "mixed/a_$name.fap"; done
head -c 300 "$data/xface/beg.fap" >mixed/b_cut.fap
printf 'not a fap file\n' >mixed/c_junk.fap
head -c 200 "$data/xface/joy.fap" >mixed/d_cut.fap
for threads in 1 8; do
  "$bin" augment mixed --count 2 --backend cpu --skip-bad -o "m$threads" --threads "$threads" \
    2>"merr$threads" || fail "--skip-bad --threads $threads: $(cat "merr$threads")"
  [ "$(wc -l <"m$threads/skipped.txt")" -eq 3 ] || fail "--threads $threads: $(cat "m$threads/skipped.txt")"
  rc=0
  "$bin" augment mixed --count 2 --backend cpu -o "s$threads" --threads "$threads" 2>"serr$threads" || rc=$?
  [ "$rc" -eq 2 ] || fail "a bad clip, --threads $threads: exit $rc"
  grep -q "mixed/b_cut.fap" "serr$threads" || fail "--threads $threads: not the first bad clip: $(cat "serr$threads")"
done
cmp -s m1/skipped.txt m8/skipped.txt || fail "skipped.txt differs between 1 and 8 threads"
cmp -s <(grep -v -e 'samples/s' -e 'listed in' merr1) <(grep -v -e 'samples/s' -e 'listed in' merr8) ||
  fail "--skip-bad's report differs between 1 and 8 threads: $(cat merr1 merr8)"
cmp -s serr1 serr8 || fail "the first bad clip's error differs between 1 and 8 threads"
diff -r -x provenance.json -x run.json m1 m8 >/dev/null || fail "a mixed corpus: outputs differ"

expect_exit 2 "threads" "$bin" sweep "${grid[@]}" -o bad --threads 5000
expect_exit 2 "threads" "$bin" augment "${aug[@]}" -o bad --threads -1
[ ! -e bad ] || fail "a refused --threads wrote bad/"
echo "threads: ok"
