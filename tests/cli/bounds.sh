#!/usr/bin/env bash
# Numbers in an input bound the work and are refused before anything is written (issue 8):
# fps out of range, table values out of range, hostile JSON; on apply and sweep, both backends.
# Usage: bounds.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
clip="$data/xface/beg.fap"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
src=$(cd "$(dirname "$0")/../.." && pwd)/data/tables

# Runs apply and sweep on both backends with "$@" added: each must exit 2 with stderr containing
# $1 and write nothing (no output file, no sweep directory).
refused_everywhere() {
  local pattern=$1 backend; shift
  for backend in cpu vulkan; do
    expect_exit 2 "$pattern" "$bin" apply "$@" -o "$tmp/out.fap" --backend "$backend"
    [ -e "$tmp/out.fap" ] && fail "apply ($backend) wrote its output: $*"
    expect_exit 2 "$pattern" "$bin" sweep "$@" -o "$tmp/sweep" --backend "$backend"
    [ -e "$tmp/sweep" ] && fail "sweep ($backend) created its directory: $*"
  done
  return 0
}

# A copy of the default tables with `sed` expression $2 applied to file $1; prints the directory.
tables_with() {
  local dir
  dir=$(mktemp -d "$tmp/tables.XXXX")
  cp "$src"/*.json "$dir/"
  sed -i "$2" "$dir/$1"
  echo "$dir"
}

# fps: the reader refuses it at the header line, naming the file.
for fps in 1e9 1e20 1e5 1001 0.5 0; do
  sed "1s/ 25 107/ $fps 107/" "$clip" >"$tmp/fps.fap"
  refused_everywhere "fps.fap:1: expected fps as a number from 1 to 1000, found \"$fps\"" \
    "$tmp/fps.fap" --preset indirect-sustained
done
sed "1s/ 25 107/ 1000 107/" "$clip" >"$tmp/fps1000.fap"
"$bin" apply "$tmp/fps1000.fap" -o "$tmp/fast.fap" --preset indirect-sustained --backend cpu \
  || fail "1000 fps refused"

# Table values: refused at load, naming the file and the JSON path.
t=$(tables_with primary.json '0,/"a": \[[^]]*\]/s//"a": [1, 1, 1, 1e308, 1, 1, 1, 1]/')
refused_everywhere "$t/primary.json: primaries.*\.a\.3: expected a value in \[0, 10\], found 1e+308" \
  "$clip" --preset direct-strong --tables "$t"
t=$(tables_with constants.json 's/"brows": 0/"brows": 1e308/')
refused_everywhere "$t/constants.json: free_phase_pi.brows: expected a value in \[-2, 2\]" \
  "$clip" --preset free --tables "$t"
t=$(tables_with constants.json 's/"eps_i0": 0.1,/"eps_i0": 0.1, "eps_i0": 0.2,/')
refused_everywhere "$t/constants.json: duplicate key \"eps_i0\"" "$clip" --tables "$t"

# A value the modifier could push past float range: refused before the run, naming the clip,
# the frame and FAP of the value, and the tables (docs/algorithm.md, "Bounds").
sed '3s/^0 [^ ]*/0 3e38/' "$clip" >"$tmp/huge.fap"
refused_everywhere "huge.fap: frame 0, open_jaw: the value 3e+38 could become .* under the default tables" \
  "$tmp/huge.fap" --preset direct-strong
t=$(tables_with constants.json 's/"free_amplitude": 0.3/"free_amplitude": 4/')
refused_everywhere "huge.fap: frame 0, open_jaw: .* under the tables in $t" \
  "$tmp/huge.fap" --preset free --tables "$t"

# JSON nested 50,000 deep (this crashed facemote with SIGSEGV): a message, not a crash.
python3 -c 'print("{\"version\": " + "[" * 50000 + "]" * 50000 + ", \"ranges\": {}}")' \
  >"$tmp/deep.json"
refused_everywhere "deep.json: version.0.0.*: nested deeper than 32 levels" \
  "$clip" --preset free --ranges "$tmp/deep.json"
t=$(tables_with secondary.json '1s/^/'"$(printf '[%.0s' $(seq 50000))"'/')
refused_everywhere "$t/secondary.json: .*nested deeper than 32 levels" "$clip" --tables "$t"
printf '{"version": 1, "ranges": {"open_jaw": [0, 1], "open_jaw": [0, 2]}}' >"$tmp/dup.json"
refused_everywhere "dup.json: ranges: duplicate key \"open_jaw\"" "$clip" --ranges "$tmp/dup.json"
echo "bounds: ok"
