#!/usr/bin/env bash
# FAP input at the reader's bounds, as a user meets it: a byte-order mark after a comment line is
# refused naming its line (it used to become the version, and apply then wrote a file facemote
# refused), and a file of one endless line is refused at that line, exit 2, nothing written.
# Usage: fap_input.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"

# The byte-order mark: accepted as the first bytes, refused after a comment line.
printf '\xef\xbb\xbf' >"$tmp/bom-first.fap"
cat "$data/xface/beg.fap" >>"$tmp/bom-first.fap"
"$bin" apply "$tmp/bom-first.fap" -o "$tmp/first-out.fap" --preset free --backend cpu \
  || fail "a leading byte-order mark was refused"
"$bin" info "$tmp/first-out.fap" >/dev/null || fail "the output of a BOM input does not read back"
{ printf '# exported\n\xef\xbb\xbf'; cat "$data/xface/beg.fap"; } >"$tmp/bom-late.fap"
expect_exit 2 "bom-late.fap:2: expected text, found a UTF-8 byte-order mark" \
  "$bin" apply "$tmp/bom-late.fap" -o "$tmp/late-out.fap" --preset free --backend cpu
[ -e "$tmp/late-out.fap" ] && fail "a refused input was written"

# One endless line: a gigabyte after the header (sparse, no disk), refused at line 2.
printf '2.1 endless 25 1\n' >"$tmp/endless.fap"
truncate -s 1G "$tmp/endless.fap"
expect_exit 2 "endless.fap:2: expected a line of at most 65536 bytes, found a longer one" \
  "$bin" info "$tmp/endless.fap"
expect_exit 2 "endless.fap:2: expected a line of at most 65536 bytes" \
  "$bin" apply "$tmp/endless.fap" -o "$tmp/endless-out.fap" --backend cpu
[ -e "$tmp/endless-out.fap" ] && fail "a refused input was written"
echo "fap_input: ok"
