#!/usr/bin/env bash
# facemote ranges: derive movement ranges from files and directories, then clamp with them.
# Usage: ranges.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"

"$bin" ranges "$data/xface" -o "$tmp/all.json" >/dev/null || fail "ranges over a directory"
"$bin" ranges "$data/xface/beg.fap" -o "$tmp/beg.json" >/dev/null || fail "ranges over a file"
grep -q '"version": 1' "$tmp/all.json" || fail "no version in ranges file"
grep -q '"open_jaw"' "$tmp/beg.json" || fail "no open_jaw range"
cmp -s "$tmp/all.json" "$tmp/beg.json" && fail "a corpus gave the same ranges as one clip"

clip="$data/xface/beg.fap"
"$bin" apply "$clip" -o "$tmp/free.fap" --preset free || fail "apply free"
"$bin" apply "$clip" -o "$tmp/clamped.fap" --preset free --ranges "$tmp/beg.json" || fail "--ranges"
cmp -s "$tmp/free.fap" "$tmp/clamped.fap" && fail "the clip's own ranges did not clamp Free"
"$bin" apply "$clip" -o "$tmp/n.fap" --preset neutral --ranges "$tmp/beg.json" --caricature 1.5 \
  || fail "--caricature"
"$bin" apply "$clip" -o "$tmp/n2.fap" --preset neutral || fail "neutral"
cmp -s "$tmp/n.fap" "$tmp/n2.fap" || fail "ranges changed a neutral output"

rc=0
"$bin" apply "$clip" -o "$tmp/x.fap" --ranges "$tmp/beg.json" --caricature 0.5 2>"$tmp/err" || rc=$?
[ "$rc" -eq 2 ] && grep -q "caricature" "$tmp/err" || fail "caricature 0.5: exit $rc"
echo '{"version": 1, "ranges": {"open_jaw": [5, -5]}}' >"$tmp/bad.json"
rc=0
"$bin" apply "$clip" -o "$tmp/x.fap" --ranges "$tmp/bad.json" 2>"$tmp/err" || rc=$?
[ "$rc" -eq 2 ] && grep -q "bad.json: ranges.open_jaw" "$tmp/err" || fail "bad ranges: exit $rc"
rc=0
"$bin" ranges "$tmp/empty-dir-missing" -o "$tmp/r.json" 2>"$tmp/err" || rc=$?
[ "$rc" -eq 2 ] || fail "missing input: exit $rc"
echo "ranges: ok"
