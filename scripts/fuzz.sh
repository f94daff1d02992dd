#!/usr/bin/env bash
# Builds the libFuzzer targets (the asan preset: clang, ASan + UBSan, build-asan/) and runs each for
# SECONDS (default 30), all at once, from its seed corpus: the FAP round trip from
# ../shared/data/fap, the JSON loaders from data/tables/ and a small ranges document, what a
# dataset directory holds from tests/fuzz/seeds/dataset/ (docs/fuzzing.md). Seeds are read in place, never copied; what the fuzzers add goes to
# build-asan/corpus/, and an input that breaks a target to build-asan/artifacts/. Exit 0 when no
# target found anything, 1 otherwise.
# Usage: bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
seconds=${1:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${FACEMOTE_SHARED_DATA:-$root/../shared/data/fap}
[ -d "$shared" ] || { echo "fuzz.sh: no shared FAP data at $shared" >&2; exit 1; }
cd "$root"
cmake --preset asan >/dev/null
cmake --build --preset asan --target facemote_fuzz_fap_roundtrip facemote_fuzz_json \
  facemote_fuzz_dataset

work=$root/build-asan
mkdir -p "$work/corpus/fap_roundtrip" "$work/corpus/json" "$work/corpus/dataset" "$work/seeds/json" \
  "$work/artifacts"
printf '{"version": 1, "ranges": {"open_jaw": [0, 320], "raise_b_midlip": [-100, 60]}}\n' \
  >"$work/seeds/json/ranges.json"

declare -A pids  # each target's process
# run TARGET SEED_DIR...: fuzzes TARGET into build-asan/fuzz-TARGET.log; the first directory is
# where libFuzzer writes, the seeds are only read.
run() {
  local target=$1; shift
  "$work/tests/fuzz/facemote_fuzz_$target" -max_total_time="$seconds" -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$work/artifacts/$target-" \
    "$work/corpus/$target" "$@" >"$work/fuzz-$target.log" 2>&1
}
# Every target at once (each one process): the stage takes SECONDS, not three times that.
run fap_roundtrip "$shared" &
pids[fap_roundtrip]=$!
run json "$root/data/tables" "$work/seeds/json" &
pids[json]=$!
run dataset -dict="$root/tests/fuzz/dataset.dict" "$root/tests/fuzz/seeds/dataset" &
pids[dataset]=$!
failed=0
for target in fap_roundtrip json dataset; do
  status=0
  wait "${pids[$target]}" || status=$?
  echo "== $target, $seconds s"
  cat "$work/fuzz-$target.log"
  [ "$status" -eq 0 ] || { echo "fuzz.sh: $target found a failure" >&2; failed=1; }
done
exit "$failed"
