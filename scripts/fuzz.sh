#!/usr/bin/env bash
# Builds the libFuzzer targets (the asan preset: clang, ASan + UBSan, build-asan/) and runs each
# for SECONDS (default 30) from its seed corpus: the FAP round trip from ../shared/data/fap, the
# JSON loaders from data/tables/ and a small ranges document (docs/fuzzing.md). Seeds are read in
# place, never copied; what the fuzzers add goes to build-asan/corpus/, and an input that breaks
# a target to build-asan/artifacts/. Exit 0 when no target found anything, 1 otherwise.
# Usage: bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
seconds=${1:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${FACEMOTE_SHARED_DATA:-$root/../shared/data/fap}
[ -d "$shared" ] || { echo "fuzz.sh: no shared FAP data at $shared" >&2; exit 1; }
cd "$root"
cmake --preset asan >/dev/null
cmake --build --preset asan --target facemote_fuzz_fap_roundtrip facemote_fuzz_json

work=$root/build-asan
mkdir -p "$work/corpus/fap_roundtrip" "$work/corpus/json" "$work/seeds/json" "$work/artifacts"
printf '{"version": 1, "ranges": {"open_jaw": [0, 320], "raise_b_midlip": [-100, 60]}}\n' \
  >"$work/seeds/json/ranges.json"

failed=0
# run TARGET SEED_DIR...: the first directory is where libFuzzer writes; the seeds are only read.
run() {
  local target=$1; shift
  echo "== $target, $seconds s"
  "$work/tests/fuzz/facemote_fuzz_$target" -max_total_time="$seconds" -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$work/artifacts/$target-" \
    "$work/corpus/$target" "$@" || { echo "fuzz.sh: $target found a failure" >&2; failed=1; }
}
run fap_roundtrip "$shared"
run json "$root/data/tables" "$work/seeds/json"
exit "$failed"
