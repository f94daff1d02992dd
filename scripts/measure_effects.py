#!/usr/bin/env python3
"""The effect of each preset (and Space alone) on the shared real clips, as docs/algorithm.md
quotes it: per FAP the ratio of the output's peak magnitude to the input's over masked-in frames,
and of open_jaw's total variation, as the range over the clips (min-max) and beg.fap's own value.

Usage: python3 scripts/measure_effects.py [BUILD/facemote] [SHARED_FAP_DIR]
Runs `facemote apply --backend cpu --masks keep` (the modifier's own output) into a temporary
directory; reads the files with the whitespace-split rules every dialect shares."""
import glob
import os
import subprocess
import sys
import tempfile

FAPS = {3: "open_jaw", 4: "lower_t_midlip", 19: "close_t_l_eyelid", 23: "yaw_l_eyeball",
        25: "pitch_l_eyeball", 31: "raise_l_i_eyebrow", 37: "squeeze_l_eyebrow"}
SETS = {"indirect-sustained": ["--preset", "indirect-sustained"],
        "direct-strong": ["--preset", "direct-strong"], "free": ["--preset", "free"],
        "space -1": ["--space", "-1"], "space +1": ["--space", "1"]}


def read_fap(path):
    """Per frame, {fap: value} of the masked-in low-level FAPs."""
    lines = [l.split() for l in open(path, encoding="latin-1").read().splitlines()
             if l.strip() and not l.lstrip().startswith("#")]
    frames = []
    for mask, values in zip(lines[1::2], lines[2::2]):
        frame, at = {}, 1
        for fap in range(1, 69):
            if mask[fap - 1] != "1":
                continue
            if fap > 2:
                frame[fap] = float(values[at])
            at += 4 if fap == 1 else 6 if fap == 2 else 1
        frames.append(frame)
    return frames


def peak(frames, fap):
    return max((abs(f[fap]) for f in frames if fap in f), default=0.0)


def variation(frames, fap):
    v = [f.get(fap, 0.0) for f in frames]
    return sum(abs(b - a) for a, b in zip(v, v[1:]))


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/facemote"
    data = sys.argv[2] if len(sys.argv) > 2 else "../shared/data/fap"
    clips = sorted(glob.glob(os.path.join(data, "xface", "*.fap")))
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in SETS.items():
            ratios = {fap: {} for fap in FAPS}
            tv = {}
            for clip in clips:
                out = os.path.join(tmp, "out.fap")
                subprocess.run([binary, "apply", clip, "-o", out, "--backend", "cpu",
                                "--masks", "keep"] + args, check=True)
                a, b = read_fap(clip), read_fap(out)
                stem = os.path.basename(clip)
                for fap in FAPS:
                    if peak(a, fap) > 0:
                        ratios[fap][stem] = peak(b, fap) / peak(a, fap)
                if variation(a, 3) > 0:
                    tv[stem] = variation(b, 3) / variation(a, 3)
                os.remove(out)
            print(f"{name}:")
            rows = [(FAPS[f], r) for f, r in ratios.items()] + [("open_jaw TV", tv)]
            for label, r in rows:
                if not r:
                    continue
                beg = f"{r['beg.fap']:.2f}" if "beg.fap" in r else "-"
                print(f"  {label:20s} peak x{min(r.values()):.2f}-{max(r.values()):.2f} "
                      f"over {len(r)} clips, beg.fap x{beg}")


if __name__ == "__main__":
    main()
