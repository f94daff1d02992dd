#!/usr/bin/env bash
# --format npy of augment and sweep: the dataset that numpy loads with no facemote code holds,
# value for value, what --format fap writes for the same jobs (checked through the docs' own
# loader, docs/examples/load_dataset.py); dataset.json names the columns, clips and provenance;
# nothing but the arrays and dataset.json is left; a failed run leaves no dataset; FAP runs
# record their provenance too; refusals are exit 2.
# Usage: dataset.sh FACEMOTE_BINARY SHARED_DATA_DIR (FACEMOTE_PYTHON3: python3 with numpy)
set -euo pipefail
bin=$1
data=$2
xface="$data/xface"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
example="$here/../../docs/examples/load_dataset.py"
py=${FACEMOTE_PYTHON3:-/usr/bin/python3}
"$py" -c 'import numpy' || fail "$py has no numpy (scripts/setup.sh installs python3-numpy)"
command -v jq >/dev/null || fail "jq missing (scripts/setup.sh installs it)"
arrays="clip_frames.npy clip_offsets.npy dataset.json expressions.npy inputs.npy job_clip.npy job_frames.npy job_offsets.npy masks.npy outputs.npy params.npy visemes.npy "

# Both formats of the same jobs, checked against each other by the example's loader. The dataset
# holds every value and the input's masks (docs/datasets.md), so the FAP files it is held to are
# written with the backend's masks as they come (--masks keep), not widened for players.
both() {
  local name=$1; shift
  "$bin" "$@" -o "$tmp/$name.npy" --format npy 2>"$tmp/err" || fail "$name npy: $(cat "$tmp/err")"
  "$bin" "$@" -o "$tmp/$name.fap" --format fap --masks keep 2>/dev/null || fail "$name fap"
  [ "$(ls -A "$tmp/$name.npy" | tr '\n' ' ')" = "$arrays" ] \
    || fail "$name: the dataset holds $(ls -A "$tmp/$name.npy")"
  "$py" "$here/dataset_check.py" "$example" "$tmp/$name.npy" "$tmp/$name.fap" >/dev/null \
    || fail "$name: the dataset differs from the FAP outputs"
}
both shared augment "$xface/beg.fap" "$xface/joy.fap" "$xface/fear.fap" --count 6 --seed 3 \
  --backend cpu
both perclip augment "$xface/anger.fap" "$xface/happy-for.fap" --count 4 --per-clip \
  --design lhs --time=-1:0 --backend cpu
both sweep sweep "$xface/beg.fap" "$xface/disgust.fap" --space 0,1 --time -1:1:3 --backend cpu
both vulkan augment "$xface/beg.fap" "$xface/joy.fap" --count 5 --backend vulkan
# --masks keep: the rows are the outputs as the backend computed them (under the default, widen,
# the writer applies widenMasks' rule itself); they too hold what the FAP files of the jobs hold.
"$bin" augment "$xface/beg.fap" "$xface/joy.fap" "$xface/fear.fap" --count 6 --seed 3 --backend cpu \
  -o "$tmp/keep.npy" --format npy --masks keep 2>"$tmp/err" || fail "keep npy: $(cat "$tmp/err")"
"$py" "$here/dataset_check.py" "$example" "$tmp/keep.npy" "$tmp/shared.fap" >/dev/null \
  || fail "keep: the dataset differs from the FAP outputs"

# dataset.json: schema, columns, clips, shapes, provenance.
meta="$tmp/shared.npy/dataset.json"
jq -e '.schema == "facemote-dataset" and .schema_version == 1 and .jobs == 18' "$meta" >/dev/null \
  || fail "dataset.json header: $(head -c 300 "$meta")"
jq -e '(.columns.outputs | length) == 51 and (.columns.inputs | length) == 68
  and .columns.inputs[2] == {"fap": 3, "name": "open_jaw"}
  and (.columns.outputs | map(.fap) | index(1)) == null' "$meta" >/dev/null || fail "columns"
jq -e '[.clips[] | .name] == ["beg", "joy", "fear"] and all(.clips[]; .fps > 0 and .frames > 0)' \
  "$meta" >/dev/null || fail "clips: $(jq -c .clips "$meta")"
jq -e '.arrays["outputs.npy"] == {"dtype": "<f4", "shape": [(.clips | map(.frames) | add) * 6, 51]}
  and .arrays["masks.npy"].dtype == "|b1" and .arrays["params.npy"].shape == [18, 4]' "$meta" \
  >/dev/null || fail "arrays: $(jq -c .arrays "$meta")"
jq -e '.command == "augment" and .design == {"kind": "sobol", "count": 6, "seed": 3,
  "per_clip": false, "ranges": {"space": [-1, 1], "weight": [-1, 1], "time": [-1, 1],
  "flow": [-1, 1]}}' "$meta" >/dev/null || fail "design: $(jq -c .design "$meta")"
jq -e '(.facemote.version | test("^[0-9]+\\.[0-9]+\\.[0-9]+$")) and (.facemote.commit | length) > 6
  and .backend.name == "cpu" and (.model.tables.hashes | length) == 3
  and all(.model.tables.hashes[]; test("^xxh3-128:[0-9a-f]{32}$")) and .model.ranges == null
  and .command_line[1:4] == ["augment", "'"$xface"'/beg.fap", "'"$xface"'/joy.fap"]' "$meta" \
  >/dev/null || fail "provenance: $(jq -c '{facemote, backend, model, command_line}' "$meta")"
jq -e '.backend.name == "vulkan" and (.backend.device | length) > 0 and (.backend.driver | length) > 0' \
  "$tmp/vulkan.npy/dataset.json" >/dev/null || fail "vulkan provenance"
jq -e '.design.kind == "lhs" and .design.per_clip and .design.ranges.time == [-1, 0]' \
  "$tmp/perclip.npy/dataset.json" >/dev/null || fail "per-clip design"
# The docs' example runs as a script too.
"$py" "$example" "$tmp/shared.npy" >"$tmp/out" || fail "the example failed: $(cat "$tmp/out")"
grep -q "18 jobs over 3 clips" "$tmp/out" || fail "example output: $(cat "$tmp/out")"

# FAP runs: provenance.json beside the manifest, and each line names its backend.
jq -e '.schema == "facemote-provenance" and .jobs == 18 and .backend.name == "cpu"
  and .design.count == 6' "$tmp/shared.fap/provenance.json" >/dev/null || fail "provenance.json"
jq -e 'select(.backend != "cpu")' "$tmp/shared.fap/manifest.jsonl" | grep -q . \
  && fail "a manifest line does not name the cpu backend"
jq -e -s 'all(.backend == "vulkan")' "$tmp/vulkan.fap/manifest.jsonl" >/dev/null \
  || fail "vulkan manifest lines"

# A run that fails midway (the device lost, docs/vulkan.md "Faults") leaves no dataset: no
# dataset.json, no array in DIR, only the staging directory a --resume continues; the resume
# then lands the whole dataset and removes the staging.
out="$tmp/lost"
lost=("$bin" augment "$xface/beg.fap" "$xface/joy.fap" -o "$out" --count 6 --backend vulkan
  --format npy)
expect_exit 1 "augment stopped: [0-9]* of 12 jobs finished, kept in $out/.dataset-staging/manifest.jsonl (add --resume to continue)" \
  env FACEMOTE_INJECT_FAULT=allocations-fail-from:65536,device-lost-at-submission:3 "${lost[@]}"
[ "$(ls -A "$out")" = ".dataset-staging" ] || fail "a failed run left $(ls -A "$out")"
"${lost[@]}" --resume 2>"$tmp/err" || fail "resume of the failed run: $(cat "$tmp/err")"
[ "$(ls -A "$out" | tr '\n' ' ')" = "$arrays" ] || fail "the resumed dataset holds $(ls -A "$out")"
"$bin" augment "$xface/beg.fap" "$xface/joy.fap" -o "$tmp/lost.fap" --count 6 --backend vulkan \
  --masks keep 2>/dev/null || fail "lost fap"
"$py" "$here/dataset_check.py" "$example" "$out" "$tmp/lost.fap" >/dev/null \
  || fail "the resumed dataset differs from the FAP outputs"

# Refusals, exit 2 and nothing written: a dataset already there, a link where an array goes,
# an unknown format.
expect_exit 2 "already holds a dataset" "$bin" augment "$xface/beg.fap" -o "$tmp/shared.npy" \
  --count 2 --format npy
mkdir "$tmp/linked"
ln -s "$tmp/elsewhere" "$tmp/linked/outputs.npy"
expect_exit 2 "$tmp/linked/outputs.npy: is a symbolic link" "$bin" augment "$xface/beg.fap" \
  -o "$tmp/linked" --count 2 --format npy
[ ! -e "$tmp/elsewhere" ] && [ "$(ls -A "$tmp/linked")" = "outputs.npy" ] || fail "wrote through"
expect_exit 2 "--format: expected fap or npy, got 'csv'" "$bin" sweep "$xface/beg.fap" \
  -o "$tmp/none" --format csv
[ -e "$tmp/none" ] && fail "a refused run wrote $tmp/none"
echo "dataset: ok"
