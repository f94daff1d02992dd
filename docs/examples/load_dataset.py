#!/usr/bin/env python3
"""Loads a facemote NumPy dataset with numpy alone and builds training triples.

    facemote augment clips/ -o data --count 100 --format npy
    python3 docs/examples/load_dataset.py data

A dataset is complete when DIR/dataset.json exists (it is written last). The arrays are memory
maps: nothing is read until it is used. docs/datasets.md describes every array (schema 1).
"""
import json
import sys

import numpy as np


def load(directory):
    """(meta, arrays): dataset.json as a dict, and every array by name, memory-mapped."""
    with open(f"{directory}/dataset.json", encoding="utf-8") as f:
        meta = json.load(f)
    if meta.get("schema") != "facemote-dataset" or meta.get("schema_version") != 1:
        raise ValueError(f"{directory}: not a facemote dataset of schema version 1")
    arrays = {name[: -len(".npy")]: np.load(f"{directory}/{name}", mmap_mode="r")
              for name in meta["arrays"]}
    return meta, arrays


def fap_file_value(x):
    """Values as a FAP file holds them: rounded half away from zero (facemote's fapFileValue)."""
    magnitude = np.abs(x)
    rounded = np.floor(magnitude)
    rounded += (magnitude - rounded) >= 0.5  # exact in float32: no x + 0.5 rounding error
    return np.copysign(rounded, x) + np.float32(0)  # + 0 turns -0 into 0


def triples(meta, arrays):
    """Yields (input, parameters, output, mask) for every job, in job order.

    input: (frames, 68) float32, the clip as read, column k = FAP k + 1 (FAPs 1 and 2 hold 0:
    their fields are in visemes/expressions). parameters: (4,) float32 space, weight, time, flow.
    output: (frames, 68) float32, the job's output as its FAP file holds it: the affected
    columns from outputs.npy, the others the input's (the modifier leaves them as they are).
    mask: (frames, 68) bool, which values the clip (and so every output of it) has.
    """
    affected = np.array([column["fap"] - 1 for column in meta["columns"]["outputs"]])
    clip_rows, job_rows = arrays["clip_offsets"], arrays["job_offsets"]
    for job in range(meta["jobs"]):
        clip = arrays["job_clip"][job]
        rows = slice(clip_rows[clip], clip_rows[clip + 1])
        source = np.asarray(arrays["inputs"][rows])
        output = fap_file_value(source)
        output[:, affected] = arrays["outputs"][job_rows[job]:job_rows[job + 1]]
        yield source, np.asarray(arrays["params"][job]), output, np.asarray(arrays["masks"][rows])


def main(directory):
    meta, arrays = load(directory)
    print(f"{directory}: {meta['jobs']} jobs over {len(meta['clips'])} clips, "
          f"made by facemote {meta['facemote']['version']} ({meta['backend']['name']})")
    for name, array in arrays.items():
        print(f"  {name + '.npy':17} {str(array.dtype):8} {array.shape}")
    source, parameters, output, mask = next(triples(meta, arrays))
    print(f"job 0: input {source.shape}, parameters {parameters.tolist()}, output {output.shape}, "
          f"{int(mask.sum())} values masked in")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: load_dataset.py DATASET_DIR")
    main(sys.argv[1])
