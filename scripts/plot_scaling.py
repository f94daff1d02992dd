#!/usr/bin/python3
"""Plots facemote_bench_scaling's CSV: time against samples, log-log, both backends.

    scripts/plot_scaling.py scaling.csv [-o docs/img/scaling.png]

Fits time = fixed + samples x per_sample to each backend's runs of each sweep, weighting each point by
1 / time (so every decade counts alike, not only the largest runs), prints the fit and the
Vulkan backend's one-time costs (the `fixed` rows) as Markdown table rows, and draws the runs,
the fits and the one-time costs as horizontal lines. Needs python3-matplotlib (scripts/setup.sh).
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIXED_NAMES = {"context": "instance + device", "backend": "backend on it (pipelines)",
               "first_run": "first run's extra (first allocation)"}


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "kind" not in rows[0]:
        sys.exit(f"{path}: not a facemote_bench_scaling CSV (no kind column)")
    return rows


def fit(samples, seconds):
    """Least squares of (fixed + samples * per) / seconds against 1; fixed kept >= 0.

    Returns (fixed, per, clamped): clamped when the free fit's fixed came out negative (the
    per-sample cost grows with size), so that the fixed cost is only known to lie below the
    smallest run; per is then the geometric mean of seconds / samples."""
    s, t = np.asarray(samples, float), np.asarray(seconds, float)
    a = np.column_stack([1 / t, s / t])
    (fixed, per), *_ = np.linalg.lstsq(a, np.ones_like(t), rcond=None)
    if fixed < 0:
        return 0.0, float(np.exp(np.mean(np.log(t / s)))), True  # per: geometric mean of t / s
    return float(fixed), float(per), False


def print_ratios(runs):
    """The CPU reference's time over the Vulkan backend's at each point both ran."""
    times = {(r["backend"], r["sweep"], r["jobs"], r["frames"]): float(r["seconds"]) for r in runs}
    print()
    print("| sweep | jobs | frames | cpu s | vulkan s | cpu / vulkan |")
    print("|---|---:|---:|---:|---:|---:|")
    for (backend, sweep, jobs, frames), cpu in times.items():
        vulkan = times.get(("vulkan", sweep, jobs, frames))
        if backend == "cpu" and vulkan:
            print(f"| {sweep} | {jobs} | {frames} | {cpu:.4g} | {vulkan:.4g} | {cpu / vulkan:.2f} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("-o", "--out", default="docs/img/scaling.png")
    args = parser.parse_args()
    rows = read_rows(args.csv)
    runs = [r for r in rows if r["kind"] == "run"]
    fig, ax = plt.subplots(figsize=(8, 5.5))
    colours = {"cpu": "tab:blue", "vulkan": "tab:red"}
    print("| backend | sweep | fixed a run | per sample | samples/s at scale | points |")
    print("|---|---|---:|---:|---:|---:|")
    for backend in sorted({r["backend"] for r in runs}):
        for sweep, marker, style in (("jobs", "o", "-"), ("frames", "s", "--")):
            # The sweeps share their first point (10 jobs x 100 frames), stored once as "jobs".
            mine = [r for r in runs if r["backend"] == backend and
                    (r["sweep"] == sweep or (sweep == "frames" and r["jobs"] == "10" and
                                             r["frames"] == "100"))]
            if not mine:
                continue
            s = [float(r["samples"]) for r in mine]
            t = [float(r["seconds"]) for r in mine]
            fixed, per, clamped = fit(s, t)
            shown = f"< {min(t) * 1e3:.2f} ms (fit: 0)" if clamped else f"{fixed * 1e3:.2f} ms"
            print(f"| {backend} | {sweep} | {shown} | {per * 1e9:.2f} ns "
                  f"| {1 / per / 1e6:.0f} M | {len(mine)} |")
            colour = colours.get(backend, "k")
            ax.scatter(s, t, marker=marker, color=colour, label=f"{backend}, {sweep} swept")
            xs = np.geomspace(min(s), max(s), 100)
            ax.plot(xs, fixed + xs * per, color=colour, ls=style, lw=1,
                    label=f"fit: {fixed * 1e3:.2f} ms + {per * 1e9:.1f} ns x samples")
    print_ratios(runs)
    print()
    print("| Vulkan one-time cost | seconds |")
    print("|---|---:|")
    for r in (r for r in rows if r["kind"] == "fixed"):
        name = FIXED_NAMES.get(r["sweep"], r["sweep"])
        print(f"| {name} | {float(r['seconds']):.3f} |")
        ax.axhline(float(r["seconds"]), color="grey", ls=":", lw=1)
        ax.text(min(float(x["samples"]) for x in runs),
                float(r["seconds"]) * 1.08, f"one-time: {name}", fontsize=7, color="grey")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("samples (jobs x frames x 51 affected FAPs)")
    ax.set_ylabel("seconds per Backend::run (best of 3; 1 above 10^6 job-frames)")
    ax.set_title("facemote: cost against work (facemote_bench_scaling)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
