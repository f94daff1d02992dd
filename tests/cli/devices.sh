#!/usr/bin/env bash
# facemote devices: lists lavapipe (CI's device) as usable with its limits, also with validation
# on; a --device index out of range is a usage error (exit 2) naming the index and the count, and
# nothing is written. Usage: bash devices.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -u
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/counting.bash"

"$bin" devices >"$tmp/devices.txt" 2>&1 || fail "devices exited $?"
grep -Eq '^\[0\] ' "$tmp/devices.txt" || fail "no device [0] listed"
grep -Eq '^  usable +yes' "$tmp/devices.txt" || fail "no usable device"
grep -Eq '^  maxStorageBufferRange +[0-9]+' "$tmp/devices.txt" || fail "no maxStorageBufferRange"
grep -Eq '^  subgroup size +[0-9]+' "$tmp/devices.txt" || fail "no subgroup size"
"$bin" devices --validate >/dev/null 2>&1 || fail "devices --validate exited $?"

"$bin" apply "$data/xface/beg.fap" -o "$tmp/out.fap" --weight 1 --backend vulkan --device 99 \
  2>"$tmp/err.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "--device 99 exited $rc, expected 2"
grep -q -- '--device 99 is out of range' "$tmp/err.txt" || fail "message: $(cat "$tmp/err.txt")"
[ ! -e "$tmp/out.fap" ] || fail "--device 99 wrote an output"

finish
