#!/usr/bin/env bash
# facemote sweep into a full file system (docs/sweep.md, "Faults"): small tmpfs mounts, on the
# CPU and Vulkan backends, full in the first batch of 256 outputs, in a later batch, and where
# the manifest needs room for a line; and the manifest's own write failing (a file size limit).
# Each time: exit 1 (saying the disk holding DIR is full, when it is), a manifest of valid JSON
# lines listing exactly the outputs on disk with their hashes, and no temporary file left. Then a
# NumPy dataset, full while its arrays or journal are written, finished by --resume.
# Needs root (mount -t tmpfs): without it the test fails, it does not skip.
# Usage: full_disk.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$(realpath "$1")
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
command -v xxhsum >/dev/null || fail "xxhsum missing (scripts/setup.sh installs xxhash)"
command -v jq >/dev/null || fail "jq missing (scripts/setup.sh installs it)"
mnt="$tmp/mnt"
mkdir "$mnt"
trap 'umount "$mnt" 2>/dev/null || true; rm -rf "$tmp"' EXIT

# Relative clip paths: the manifest's lines are as long on every machine, so the sizes below
# fill the disk at the same points everywhere. 1-frame outputs take a page of the tmpfs each;
# 250-frame outputs take 15.
cd "$tmp"
"$bin" synth -o small --count 20 --frames 1 >/dev/null
"$bin" synth -o large --count 4 >/dev/null
small=(small --space -1:1:9 --time -1:1:9)  # 1,620 jobs
large=(large --space -1:1:9 --time -1:1:9)  # 324 jobs

# DIR's manifest is whole JSON lines, each naming an output present with its hash, and DIR holds
# no other file (no temporary, no unlisted output).
check_stopped() {
  local dir=$1
  [ -z "$(tail -c1 "$dir/manifest.jsonl")" ] || fail "$dir/manifest.jsonl: its last line is cut"
  jq -r -R 'fromjson | "\(.hash | ltrimstr("xxh3-128:"))  \(.output)"' \
    <"$dir/manifest.jsonl" >"$tmp/listed" || fail "$dir/manifest.jsonl: not valid JSON lines"
  if [ -s "$tmp/listed" ]; then
    # (xxhsum draws progress on stderr: kept for a failure's message only)
    (cd "$dir" && cut -d' ' -f3 "$tmp/listed" | xargs xxhsum -H2 --) >"$tmp/hashed" 2>"$tmp/xxh" \
      || fail "$dir: a listed output is missing: $(tr '\r' '\n' <"$tmp/xxh" | grep -v '^ *$')"
    cmp -s "$tmp/listed" "$tmp/hashed" || fail "$dir: hashes differ from the manifest's"
  fi
  local listed present
  listed=$(cut -d' ' -f3 "$tmp/listed" | sort)
  present=$(cd "$dir" && find . -type f ! -name manifest.jsonl ! -name provenance.json ! -name run.json | sed 's|^\./||' | sort)
  [ "$present" = "$listed" ] \
    || fail "$dir holds files the manifest does not list: $(comm -13 <(echo "$listed") <(echo "$present") | head -3)"
}

# Mounts a tmpfs with options $1 ("size=64k", "nr_inodes=5,size=1m") on $mnt.
mount_tmpfs() {
  mount -t tmpfs -o "$1" tmpfs "$mnt" 2>"$tmp/err" \
    || fail "cannot mount a tmpfs ($1) on $mnt, which this test needs (as root); failing, not skipping: $(cat "$tmp/err")"
}

# Sweeps into a tmpfs mounted with options $1 on backend $2 (the rest: clips and lists, $3 the
# job count): exit 1, full disk, checked; sets $listed and $step (what failed: "temporary" or
# "manifest").
sweep_full() {
  local options=$1 backend=$2 jobs=$3
  shift 3
  mount_tmpfs "$options"
  expect_exit 1 "sweep stopped, the disk holding $mnt/out is full: [0-9]* of $jobs jobs finished" \
    "$bin" sweep "$@" -o "$mnt/out" --backend "$backend"
  check_stopped "$mnt/out"
  listed=$(wc -l <"$mnt/out/manifest.jsonl")
  grep -q "full: $listed of $jobs jobs finished" "$tmp/err" || fail "the count differs: $(cat "$tmp/err")"
  step=other
  grep -q "cannot write temporary file: No space left on device" "$tmp/err" && step=temporary
  grep -q "manifest.jsonl: cannot reserve space for .*: No space left on device" "$tmp/err" \
    && step=manifest
  umount "$mnt"
}

for backend in cpu vulkan; do
  # Full in the first batch: some outputs listed, fewer than a batch.
  sweep_full size=1m "$backend" 324 "${large[@]}"
  ((listed > 0 && listed < 256)) || fail "$backend, first batch: $listed listed"
  # Full in a later batch: the first batches stay listed.
  sweep_full size=2m "$backend" 1620 "${small[@]}"
  ((listed > 256 && listed < 1620)) || fail "$backend, later batch: $listed listed"
done

# Page by page from 2 to 30 pages: every size stops cleanly, and among them the disk fills both
# when an output is written and when the manifest reserves room for its line (a manifest page
# holds about 20 lines, so one size near 21 pages is the manifest's).
declare -A steps=()
for pages in $(seq 2 30); do
  sweep_full "size=$((pages * 4))k" cpu 1620 "${small[@]}"
  steps[$step]=$pages
done
[ -n "${steps[temporary]:-}" ] || fail "no size filled the disk at an output"
[ -n "${steps[manifest]:-}" ] || fail "no size filled the disk at the manifest"
[ -z "${steps[other]:-}" ] || fail "at ${steps[other]} pages the sweep stopped at another step"
pages=${steps[manifest]}
for size in $(((pages - 1) * 4))k $((pages * 4))k $(((pages + 1) * 4))k; do
  sweep_full "size=$size" vulkan 1620 "${small[@]}"
done

# Out of inodes (the root, DIR and 4 clip directories take 6): a clip's directory, then
# run.json, then the manifest, then provenance.json cannot be created (exit 1, the disk full, no
# job run, nothing left but directories, run.json and the empty manifest); then the first
# output's temporary cannot (an empty manifest: nothing finished).
for inodes in 5 6 7 8; do
  mount_tmpfs "nr_inodes=$inodes,size=1m"
  expect_exit 1 "error: the disk holding $mnt/out is full: $mnt/out/.*: cannot create.*: No space left on device" \
    "$bin" sweep "${large[@]}" -o "$mnt/out" --backend cpu
  [ -z "$(find "$mnt" -type f ! -name run.json ! \( -name manifest.jsonl -empty \))" ] \
    || fail "$inodes inodes: files left: $(find "$mnt" -type f)"
  umount "$mnt"
done
sweep_full "nr_inodes=9,size=1m" cpu 324 "${large[@]}"
((listed == 0)) || fail "9 inodes: $listed listed"

# The manifest's write itself fails (past a 64 KiB file size limit, where no reservation helps):
# the first batch stays listed, the second batch's outputs are removed with their lines.
for backend in cpu vulkan; do
  rm -rf limited
  rc=0
  (trap '' XFSZ && ulimit -f 64 && exec "$bin" sweep "${small[@]}" -o limited --backend "$backend") \
    2>"$tmp/err" || rc=$?
  [ "$rc" -eq 1 ] || fail "$backend, file size limit: exit $rc: $(cat "$tmp/err")"
  grep -q "256 of 1620 jobs finished, listed in limited/manifest.jsonl: limited/manifest.jsonl: cannot append" \
    "$tmp/err" || fail "$backend, file size limit: $(cat "$tmp/err")"
  check_stopped limited
  [ "$(wc -l <limited/manifest.jsonl)" -eq 256 ] || fail "$backend, file size limit: not 256 lines"
done
# A NumPy dataset into a full file system: the jobs' arrays fit, then the clips' arrays (laid out
# beside the run) or the journal do not. Each size: exit 1 saying the disk is full, the jobs
# written kept, no temporary left; once the file system grows, --resume finishes a dataset the
# same as one made on a roomy disk. 8 jobs: outputs.npy takes 408 KB, inputs.npy 272 KB.
npy=(large --space -1,1 --format npy)
for backend in cpu vulkan; do  # (backends may differ by 1 count at a rounding tie)
  "$bin" sweep "${npy[@]}" -o "$tmp/npy-$backend" --backend "$backend" 2>/dev/null
  for size in 500k 600k 700k 800k; do
    mount_tmpfs "size=$size"
    expect_exit 1 "sweep stopped, the disk holding $mnt/out is full: [0-8] of 8 jobs finished, kept in" \
      "$bin" sweep "${npy[@]}" -o "$mnt/out" --backend "$backend"
    grep -q "No space left on device" "$tmp/err" || fail "npy, $size: $(cat "$tmp/err")"
    left=$(find "$mnt" -name '*.tmp-*')
    [ -z "$left" ] || fail "npy, $size: temporaries left: $left"
    mount -o remount,size=4m "$mnt" || fail "cannot grow the tmpfs on $mnt"
    "$bin" sweep "${npy[@]}" -o "$mnt/out" --backend "$backend" --resume 2>"$tmp/err" >/dev/null \
      || fail "npy, $size, $backend: the resume failed: $(cat "$tmp/err")"
    for array in "$tmp/npy-$backend"/*.npy; do
      cmp -s "$array" "$mnt/out/$(basename "$array")" \
        || fail "npy, $size, $backend: $(basename "$array") differs from a run on a roomy disk"
    done
    umount "$mnt"
  done
done
echo "full_disk: ok"
