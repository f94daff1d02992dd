#!/usr/bin/env bash
# facemote conform: the Vulkan backend (lavapipe here) against the CPU reference on real clips,
# per FAP within tolerance (exit 0), with a JSON report of every affected FAP; the reference
# against itself is exact; bad input exits 2 and writes no report.
# Usage: bash conform.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -u
bin=$1
xface=$2/xface
source "$(dirname "${BASH_SOURCE[0]}")/counting.bash"

"$bin" conform "$xface/beg.fap" "$xface/joy.fap" --count 4 --seed 3 --json "$tmp/r.json" \
  >"$tmp/out" 2>&1 || fail "conform on vulkan exited $?: $(tail -3 "$tmp/out")"
grep -q '^conform: 8 jobs (2 clips x 4 sets) on vulkan (.*[a-z].*): every FAP within tolerance$' "$tmp/out" ||
  fail "no summary line: $(tail -2 "$tmp/out")"
[ "$(grep -c '^[0-9]* [a-z_]*: worst ' "$tmp/out")" -eq 51 ] || fail "not 51 FAP lines"
/usr/bin/python3 - "$tmp/r.json" <<'PY' || fail "the JSON report is wrong"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["version"] == 2 and r["jobs"] == 8 and r["violated"] is False, r
assert r["backend"] == "vulkan" and r["device"] and r["device"] != "vulkan" and r["driver"], r
assert len(r["faps"]) == 51
for f in r["faps"]:
    assert f["worst_ratio"] <= 1 and f["differ_more"] == 0 and f["samples"] > 0, f
    assert 0 <= f["differ_by_one"] <= f["written"], f
PY

"$bin" conform "$xface/beg.fap" --preset free,indirect-sustained --backend cpu >"$tmp/cpu" 2>&1 ||
  fail "conform cpu vs cpu exited $?"
grep -q 'worst 0 of tolerance' "$tmp/cpu" || fail "the reference against itself is not exact"
grep -q 'one count apart 0%' "$tmp/cpu" || fail "the reference against itself differs in counts"

"$bin" conform "$tmp/nothere.fap" --json "$tmp/bad.json" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "a missing clip did not exit 2"
grep -q nothere.fap "$tmp/err" || fail "the error does not name the clip"
[ -e "$tmp/bad.json" ] && fail "a refused conform wrote its report"
"$bin" conform "$xface/beg.fap" --count 0 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "--count 0 did not exit 2"
finish
