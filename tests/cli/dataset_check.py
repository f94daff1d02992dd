#!/usr/bin/env python3
"""Checks a NumPy dataset against FAP output of the same jobs, value for value, through the
docs' example loader (docs/examples/load_dataset.py): tests/cli/dataset.sh runs it.

Usage: dataset_check.py EXAMPLE.py NPY_DIR FAP_DIR
Every job's output (mask, every masked-in value, FAP 1/2 fields) must be what its FAP file
holds, its parameters the manifest's, and its input the input file's values.
"""
import importlib.util
import json
import sys

import numpy as np


def read_fap(path):
    """(fps, mask (frames, 68) bool, values dict (frame, fap) -> list of numbers)."""
    with open(path, encoding="utf-8") as f:
        lines = [line for line in f.read().splitlines() if line and not line.startswith("#")]
    _, _, fps, frames = lines[0].split()
    frames = int(frames)
    mask = np.zeros((frames, 68), dtype=bool)
    values = {}
    for f in range(frames):
        bits = [int(b) for b in lines[1 + 2 * f].split()[:68]]
        mask[f] = bits
        fields = [float(v) for v in lines[2 + 2 * f].split()[1:]]
        for fap in range(1, 69):
            if bits[fap - 1]:
                n = 4 if fap == 1 else 6 if fap == 2 else 1
                values[(f, fap)], fields = fields[:n], fields[n:]
        assert not fields, f"{path}: frame {f}: fields left over"
    return float(fps), mask, values


def check_job(job, triple, arrays, fap_file, clip_rows):
    source, params, output, mask = triple
    fps, file_mask, values = read_fap(fap_file)
    assert np.array_equal(mask, file_mask), f"job {job}: masks differ from {fap_file}"
    clip = arrays["job_clip"][job]
    rows = slice(clip_rows[clip], clip_rows[clip + 1])
    visemes, expressions = arrays["visemes"][rows], arrays["expressions"][rows]
    for (f, fap), fields in values.items():
        if fap == 1:
            got = example.fap_file_value(np.asarray(visemes[f])).tolist()
        elif fap == 2:
            got = example.fap_file_value(np.asarray(expressions[f])).tolist()
        else:
            got = [float(output[f, fap - 1])]
        assert got == fields, f"job {job} frame {f} FAP {fap}: dataset {got}, {fap_file} {fields}"
    return fps


def main(npy_dir, fap_dir):
    meta, arrays = example.load(npy_dir)
    with open(f"{fap_dir}/manifest.jsonl", encoding="utf-8") as f:
        manifest = {line["job"]: line for line in map(json.loads, f)}
    assert len(manifest) == meta["jobs"], f"{len(manifest)} FAP jobs, {meta['jobs']} in dataset"
    clip_rows = arrays["clip_offsets"]
    inputs_checked = set()
    for job, triple in enumerate(example.triples(meta, arrays)):
        line = manifest[job]
        source, params = triple[0], triple[1]
        want = np.array([line[k] for k in ("space", "weight", "time", "flow")], dtype=np.float32)
        assert np.array_equal(params, want), f"job {job}: params {params}, manifest {want}"
        clip = int(arrays["job_clip"][job])
        assert meta["clips"][clip]["path"] == line["clip"], f"job {job}: clip differs"
        fps = check_job(job, triple, arrays, f"{fap_dir}/{line['output']}", clip_rows)
        assert meta["clips"][clip]["fps"] == fps, f"job {job}: fps differs"
        if clip not in inputs_checked:  # the input pairs: the clip as read, masked-in values
            _, in_mask, in_values = read_fap(line["clip"])
            for (f, fap), fields in in_values.items():
                if fap > 2:
                    assert [float(source[f, fap - 1])] == fields, f"clip {clip} frame {f} FAP {fap}"
            assert np.array_equal(in_mask, triple[3]), f"clip {clip}: input masks differ"
            inputs_checked.add(clip)
    assert len(inputs_checked) == len(meta["clips"]), "a clip had no job"
    print(f"dataset check: {meta['jobs']} jobs agree with {fap_dir}")


if __name__ == "__main__":
    spec = importlib.util.spec_from_file_location("load_dataset", sys.argv[1])
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    main(sys.argv[2], sys.argv[3])
