#!/usr/bin/env bash
# --progress: under a pseudo-terminal (script) the sweep draws one progress line on stderr,
# redrawn in place (\r) and erased before the summary; not on a terminal (auto) or with never,
# stderr is just the summary; the outputs never hold progress text. FACEMOTE_TRACE=1's phase
# lines go to stderr too.
# Usage: progress.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
command -v script >/dev/null || fail "script (util-linux) missing"

sweep="$bin sweep $data/xface --space -1:1:7 --time -1:1:6 --backend cpu"
script -qfec "$sweep -o $tmp/tty" "$tmp/typescript" >/dev/null </dev/null \
  || fail "sweep under a terminal: $(cat "$tmp/typescript")"
grep -aq $'\rsweep: [0-9]*/252 jobs ([0-9]*%), .* samples/s, ETA ' "$tmp/typescript" \
  || fail "no progress line on the terminal: $(od -c "$tmp/typescript" | head)"
grep -aq $'\r\e\\[K'"sweep: 252 jobs, .* samples/s, backend cpu" "$tmp/typescript" \
  || fail "the progress line is not erased before the summary: $(od -c "$tmp/typescript" | tail)"
grep -rlaq 'jobs (' "$tmp/tty" && fail "progress text in the outputs"

# Not a terminal: auto draws nothing; never draws nothing on a terminal; always draws anywhere.
$sweep -o "$tmp/file" 2>"$tmp/err" || fail "sweep: $(cat "$tmp/err")"
[ "$(wc -l <"$tmp/err")" -eq 1 ] && ! grep -q $'\r' "$tmp/err" || fail "auto off a terminal: $(cat -A "$tmp/err")"
script -qfec "$sweep -o $tmp/never --progress never" "$tmp/typescript" >/dev/null </dev/null
grep -aq $'\r''sweep: [0-9]*/' "$tmp/typescript" && fail "--progress never drew a line"
$sweep -o "$tmp/always" --progress always 2>"$tmp/err" || fail "always: $(cat "$tmp/err")"
grep -q $'\r''sweep: [0-9]*/252 jobs' "$tmp/err" || fail "--progress always drew nothing"
cmp -s <(cd "$tmp/tty" && find . -name '*.fap' -exec xxhsum -H2 {} + | sort) \
  <(cd "$tmp/file" && find . -name '*.fap' -exec xxhsum -H2 {} + | sort) \
  || fail "outputs differ with the progress line on"
expect_exit 2 "--progress: expected auto, always or never, got 'yes'" $sweep -o "$tmp/bad" --progress yes

# FACEMOTE_TRACE=1: each phase's end on stderr, in order, from start to the outputs complete; only
# "1" turns it on; the outputs are the same.
FACEMOTE_TRACE=1 $sweep -o "$tmp/traced" 2>"$tmp/err" >/dev/null || fail "traced sweep: $(cat "$tmp/err")"
phases=$(sed -n 's/^facemote: trace: [0-9.]* ms: //p' "$tmp/err" | tr '\n' '|')
[ "$phases" = "start|sweep: clips read, jobs planned|backend made|run identity hashed|jobs validated|first output written|last output written|outputs complete|" ] \
  || fail "FACEMOTE_TRACE=1: phases $phases"
sed -n 's/^facemote: trace: \([0-9.]*\) ms: .*/\1/p' "$tmp/err" | sort -c -n || fail "trace times not in order"
FACEMOTE_TRACE=yes $sweep -o "$tmp/untraced" 2>"$tmp/err" >/dev/null || fail "sweep: $(cat "$tmp/err")"
grep -q "trace:" "$tmp/err" && fail "FACEMOTE_TRACE=yes traced: $(cat "$tmp/err")"
diff -r "$tmp/traced" "$tmp/file" -x provenance.json -x run.json -x manifest.jsonl >/dev/null \
  || fail "outputs differ with FACEMOTE_TRACE=1"
echo "progress.sh: ok"
