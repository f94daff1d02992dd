# Sourced by the tests of runs that write dataset directories (resume.sh, shards.sh, slurm.sh,
# corpus.sh): checking a manifest against the files, and comparing two directories. Needs jq
# and xxhsum (scripts/setup.sh).

# Every whole line of $1/$3 (default manifest.jsonl) names a file that exists with the line's
# xxh3-128. With "tolerate-cut-tail" as $2, a last line without its newline (a kill mid-write)
# is skipped; otherwise it fails.
check_manifest() {
  local dir=$1 manifest=${3:-manifest.jsonl} lines
  lines=$(mktemp)
  cp "$dir/$manifest" "$lines"
  if [ -s "$lines" ] && [ -n "$(tail -c1 "$lines")" ]; then
    [ "${2:-}" = tolerate-cut-tail ] || fail "$dir/$manifest: its last line is cut"
    sed -i '$d' "$lines"
  fi
  jq -r -R 'fromjson | "\(.hash | ltrimstr("xxh3-128:"))  \(.output)"' <"$lines" >"$lines.listed" \
    || fail "$dir/$manifest: not valid JSON lines"
  if [ -s "$lines.listed" ]; then
    (cd "$dir" && cut -d' ' -f3 "$lines.listed" | xargs xxhsum -H2 --) >"$lines.hashed" 2>/dev/null \
      || fail "$dir/$manifest lists an output that is missing"
    cmp -s "$lines.listed" "$lines.hashed" || fail "$dir/$manifest: hashes differ from the files'"
  fi
  rm -f "$lines" "$lines.listed" "$lines.hashed"
}

# Every file, link and directory under $1 with its type, and each file's hash (the manifest's
# over its sorted lines): what "bitwise the same, manifest line order aside" compares.
snapshot() {
  (cd "$1" && find . -mindepth 1 ! -type f -printf '%y %p\n' | sort \
    && find . -type f ! -path ./manifest.jsonl -print0 | sort -z | xargs -0 -r xxhsum -H2 -- 2>/dev/null \
    && if [ -f manifest.jsonl ]; then echo "$(sort manifest.jsonl | xxhsum -H2 | cut -d' ' -f1) manifest.jsonl, sorted"; fi)
}

# Whether directories $1 and $2 hold the same files, bit for bit, manifest order aside; prints
# the differences when not.
same_dataset() {
  diff <(snapshot "$1") <(snapshot "$2") >&2
}
