#!/usr/bin/env bash
# Where the writing commands (apply, sweep, ranges, plot, synth) may write (docs/sweep.md,
# "Links and special files"): never onto one of their inputs under any name (the path, a
# symbolic or a hard link), never onto a FIFO, a device, a directory or a link, and never
# through a link inside a sweep's DIR; `-o -` is standard output for apply and ranges. Every
# refusal exits 2 and changes nothing.
# Usage: outputs.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$(realpath "$1")
data=$(realpath "$2")
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
cd "$tmp"
cp "$data/xface/beg.fap" in.fap
ln in.fap hard.fap
ln -s "$tmp/in.fap" soft.fap
ln -s "$tmp/nowhere.fap" dangling.fap
mkfifo fifo
mkdir dir
before=$(cksum <in.fap)
unchanged() {
  [ "$(cksum <in.fap)" = "$before" ] || fail "$1 changed the input"
  [ -p fifo ] && [ -c /dev/null ] && [ -L dangling.fap ] && [ -d dir ] || fail "$1 replaced a file"
  [ ! -e nowhere.fap ] || fail "$1 wrote through a dangling link"
}

# Onto an input, by every name, for every command that reads inputs.
for out in in.fap ./in.fap hard.fap soft.fap; do
  expect_exit 2 "$out: is the input in.fap; refusing to overwrite it" \
    "$bin" apply in.fap -o "$out" --backend cpu
  expect_exit 2 "$out: is the input in.fap; refusing" "$bin" ranges in.fap -o "$out"
  expect_exit 2 "$out: is the input in.fap; refusing" "$bin" plot in.fap --fap open_jaw -o "$out"
  unchanged "an output named $out"
done
mkdir clips
cp in.fap clips/a.fap
expect_exit 2 "clips/a.fap: is the input clips/a.fap" "$bin" ranges clips -o clips/a.fap
"$bin" ranges in.fap -o r.json >/dev/null
expect_exit 2 "r.json: is the input r.json" "$bin" apply in.fap -o r.json --ranges r.json --backend cpu

# Onto what is not a regular file: a FIFO, a device, a directory, a link; an empty name.
for cmd in "apply in.fap" "ranges in.fap" "plot in.fap --fap open_jaw"; do
  # shellcheck disable=SC2086
  {
    expect_exit 2 "fifo: is a FIFO, not a regular file; refusing to replace it" "$bin" $cmd -o fifo
    expect_exit 2 "/dev/null: is a device, not a regular file" "$bin" $cmd -o /dev/null
    expect_exit 2 "dir: is a directory; expected a file name" "$bin" $cmd -o dir
    expect_exit 2 "dangling.fap: is a symbolic link; facemote neither writes through" "$bin" $cmd -o dangling.fap
    expect_exit 2 "the output is an empty path" "$bin" $cmd -o ""
    expect_exit 2 "missing/x: its directory missing does not exist" "$bin" $cmd -o missing/x
  }
  unchanged "$cmd"
done
mkdir synth
mkfifo synth/synth_001.fap
expect_exit 2 "synth/synth_001.fap: is a FIFO" "$bin" synth -o synth --count 2
[ ! -e synth/synth_000.fap ] && [ -p synth/synth_001.fap ] || fail "a refused synth wrote"

# -o - writes to standard output what -o FILE writes to the file; never when it is an input.
"$bin" apply in.fap -o free.fap --preset free --backend cpu
"$bin" apply in.fap -o - --preset free --backend cpu >stdout.fap
cmp -s free.fap stdout.fap || fail "apply -o - differs from apply -o FILE"
"$bin" ranges in.fap -o - >stdout.json 2>err || fail "ranges -o -"
cmp -s r.json stdout.json || fail "ranges -o - differs from ranges -o FILE"
grep -q "^-: ranges of [0-9]* FAPs from 1 clip$" err || fail "ranges -o - summary: $(cat err)"
expect_exit 2 "standard output is the input in.fap" sh -c "'$bin' apply in.fap -o - --backend cpu >>in.fap"
unchanged "apply -o - onto the input"

# A sweep never writes through a link in DIR: one where a clip's directory goes is refused,
# whether it leads to the input's folder (whose file is named like the output) or elsewhere.
mkdir inputs elsewhere out
name=s+0.00_w+0.00_t+0.00_f+0.00
cp in.fap "inputs/$name.fap"
ln -s ../inputs "out/$name"
expect_exit 2 "out/$name: is a symbolic link; refusing to write through it" \
  "$bin" sweep "inputs/$name.fap" -o out --backend cpu
cmp -s in.fap "inputs/$name.fap" || fail "the sweep replaced its input through a link"
ln -s ../elsewhere out/in
expect_exit 2 "out/in: is a symbolic link" "$bin" sweep in.fap -o out --backend cpu
[ -z "$(ls -A elsewhere)" ] && [ ! -e out/manifest.jsonl ] || fail "a refused sweep wrote"
# A link where an output goes is replaced by the output; what it pointed at stays as it was.
mkdir -p out2/soft
ln -s "$tmp/in.fap" "out2/soft/$name.fap"
"$bin" sweep soft.fap -o out2 --backend cpu 2>/dev/null || fail "sweep over a link at an output's name"
[ -f "out2/soft/$name.fap" ] && [ ! -L "out2/soft/$name.fap" ] || fail "the link at the output's name stayed"
unchanged "a sweep over a link at an output's name"
# A hard link to the input where an output goes: the output replaces the link, not the input.
mkdir -p out3/in
ln in.fap "out3/in/$name.fap"
"$bin" sweep in.fap -o out3 --backend cpu 2>/dev/null || fail "sweep over a hard link to its input"
cmp -s in.fap "out3/in/$name.fap" && fail "the output at a hard link's name is still the input"
unchanged "a sweep over a hard link to its input"
# DIR itself may be a link: the user named it.
mkdir real
ln -s real linked
"$bin" sweep in.fap -o linked --backend cpu 2>/dev/null || fail "sweep into a linked DIR"
[ -f "real/in/$name.fap" ] && [ -f real/manifest.jsonl ] || fail "the linked DIR's outputs"
echo "outputs: ok"
