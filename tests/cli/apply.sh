#!/usr/bin/env bash
# facemote apply as a user runs it: presets, neutral identity, refusing to overwrite the input,
# bad parameters and broken tables (exit 2 with a message).
# Usage: apply.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
clip="$data/xface/beg.fap"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"

for preset in neutral indirect-sustained direct-strong free; do
  "$bin" apply "$clip" -o "$tmp/$preset.fap" --preset "$preset" || fail "preset $preset"
  "$bin" apply "$tmp/$preset.fap" -o "$tmp/$preset.again.fap" --preset neutral \
    || fail "output of $preset is not readable"
  # Neutral of a written file is that file again: the writer is the portable dialect.
  cmp -s "$tmp/$preset.fap" "$tmp/$preset.again.fap" || fail "neutral changed the $preset output"
done
cmp -s "$tmp/neutral.fap" "$tmp/free.fap" && fail "free gave the neutral output"
"$bin" apply "$clip" -o "$tmp/explicit.fap" --space -1 --time -1 || fail "explicit values"
cmp -s "$tmp/explicit.fap" "$tmp/indirect-sustained.fap" || fail "explicit != preset values"

# Never overwrites its input, under any name.
cp "$clip" "$tmp/in.fap"
before=$(cksum <"$tmp/in.fap")
expect_exit 2 "refusing to overwrite" "$bin" apply "$tmp/in.fap" -o "$tmp/in.fap" --preset free
expect_exit 2 "refusing to overwrite" "$bin" apply "$tmp/in.fap" -o "$tmp/./in.fap" --preset free
ln -s "$tmp/in.fap" "$tmp/link.fap"
expect_exit 2 "refusing to overwrite" "$bin" apply "$tmp/in.fap" -o "$tmp/link.fap" --time 1
[ "$(cksum <"$tmp/in.fap")" = "$before" ] || fail "input changed"

expect_exit 2 "outside \[-1, 1\]" "$bin" apply "$clip" -o "$tmp/x.fap" --weight 1.5
expect_exit 2 "--flow: 'nan' is not a number" "$bin" apply "$clip" -o "$tmp/x.fap" --flow nan
# Parameters are read as sweep reads its lists: the same messages (issue 8).
expect_exit 2 "--space: '1e-400' underflows" "$bin" apply "$clip" -o "$tmp/x.fap" --space 1e-400
expect_exit 2 "--time: '+-5' is not a number" "$bin" apply "$clip" -o "$tmp/x.fap" --time +-5
expect_exit 2 "--time: '+-0.5' is not a number" "$bin" apply "$clip" -o "$tmp/x.fap" --time=+-0.5
expect_exit 2 "--weight: '1e400' is outside" "$bin" apply "$clip" -o "$tmp/x.fap" --weight 1e400
expect_exit 2 "unknown preset" "$bin" apply "$clip" -o "$tmp/x.fap" --preset angry
expect_exit 2 "excludes" "$bin" apply "$clip" -o "$tmp/x.fap" --preset free --time 1
expect_exit 2 "unknown backend" "$bin" apply "$clip" -o "$tmp/x.fap" --backend abacus
expect_exit 2 "needs --ranges" "$bin" apply "$clip" -o "$tmp/x.fap" --caricature 2
[ -e "$tmp/x.fap" ] && fail "a failed apply wrote its output"

# --tables: a copy of the defaults works; a broken file is named with its JSON path.
src=$(cd "$(dirname "$0")/../.." && pwd)/data/tables
mkdir "$tmp/tables"
cp "$src"/*.json "$tmp/tables/"
"$bin" apply "$clip" -o "$tmp/t.fap" --preset direct-strong --tables "$tmp/tables" || fail "--tables"
cmp -s "$tmp/t.fap" "$tmp/direct-strong.fap" || fail "--tables with the defaults differs"
sed -i 's/"eps_i0": 0.1/"eps_i0": -1/' "$tmp/tables/constants.json"
expect_exit 2 "constants.json: eps_i0" "$bin" apply "$clip" -o "$tmp/x.fap" --tables "$tmp/tables"
rm "$tmp/tables/primary.json"
expect_exit 2 "primary.json" "$bin" apply "$clip" -o "$tmp/x.fap" --tables "$tmp/tables"
echo "apply: ok"
