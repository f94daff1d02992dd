#!/usr/bin/env python3
"""`facemote apply` wall time against samples on each backend, and the cost model auto uses.

Runs `facemote apply --preset free` on one real clip and on synthesized clips of growing length,
`--backend cpu`, `auto` and `vulkan` alternately (the caches warmed first, in a temporary
XDG_CACHE_HOME), several repetitions each, and prints the median of each. Vulkan's fixed cost is
its median minus the CPU's on the real clip (5,508 samples: the per-sample parts are under a
millisecond there); the per-sample costs come from the kernel benchmark (--cpu-ns, --vulkan-ns:
facemote_bench_modifier's W1, docs/performance.md), because in `apply` the text parsing and
writing, the same on both backends, dwarf the kernels' difference (the fit over clip lengths is
printed too). The crossover is where the two lines meet: the constants of cli/auto_choice.cpp
(docs/performance.md, "Small jobs"). It reports; it never asserts.

    python3 bench/small_jobs.py [--facemote build/facemote] [--reps 7] [--frames 1000,4000]
    python3 bench/small_jobs.py --baseline OLD_BINARY   # also the same runs of another build
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

AFFECTED_FAPS = 51  # samples = frames x affected FAPs (docs/performance.md)
BACKENDS = ("cpu", "auto", "vulkan")


def run_apply(binary, clip, backend, out, env):
    start = time.perf_counter()
    subprocess.run([binary, "apply", clip, "-o", out, "--preset", "free", "--backend", backend],
                   check=True, env=env, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def frames_of(clip):
    with open(clip) as f:
        return int(f.readline().split()[-1])


def synthesize(binary, directory, frames, env):
    subprocess.run([binary, "synth", "-o", directory, "--count", "1", "--frames", str(frames)],
                   check=True, env=env, stdout=subprocess.DEVNULL)
    return os.path.join(directory, "synth_000.fap")


def fit(points):
    """Least squares of seconds = a + b x samples over (samples, seconds) points."""
    n = len(points)
    mx = sum(s for s, _ in points) / n
    my = sum(t for _, t in points) / n
    sxx = sum((s - mx) ** 2 for s, _ in points)
    b = sum((s - mx) * (t - my) for s, t in points) / sxx
    return my - b * mx, b


def measure(binaries, clips, reps, env, tmp):
    """{(label, backend): {clip: [seconds...]}}, every run of one clip alternating."""
    times = {}
    for clip in clips:
        for label, binary in binaries:
            run_apply(binary, clip, "vulkan", os.path.join(tmp, "warm.fap"), env)  # warm caches
        for _ in range(reps):
            for label, binary in binaries:
                for backend in BACKENDS:
                    t = run_apply(binary, clip, backend, os.path.join(tmp, "out.fap"), env)
                    times.setdefault((label, backend), {}).setdefault(clip, []).append(t)
    return times


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--facemote", default=os.path.join(here, "..", "build", "facemote"))
    parser.add_argument("--baseline", help="another facemote binary run beside it")
    parser.add_argument("--reps", type=int, default=7)
    parser.add_argument("--cpu-ns", type=float, default=18.5, help="CPU kernel ns a sample")
    parser.add_argument("--vulkan-ns", type=float, default=5.3, help="Vulkan kernel ns a sample")
    parser.add_argument("--clip", default=os.path.join(here, "..", "..", "shared", "data", "fap",
                                                       "xface", "joy.fap"))
    parser.add_argument("--frames", default="1000,4000,16000")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, XDG_CACHE_HOME=os.path.join(tmp, "cache"))
        clips = [args.clip]
        for frames in [int(f) for f in args.frames.split(",") if f]:
            clips.append(synthesize(args.facemote, os.path.join(tmp, str(frames)), frames, env))
        binaries = [("new", args.facemote)] + ([("base", args.baseline)] if args.baseline else [])
        print("load before:", os.getloadavg())
        times = measure(binaries, clips, args.reps, env, tmp)
        print("load after: ", os.getloadavg())
        print(f"{'clip':>12} {'samples':>9} " +
              " ".join(f"{label + '/' + b:>12}" for label, b in times) + "   (median s)")
        for clip in clips:
            samples = frames_of(clip) * AFFECTED_FAPS
            medians = [statistics.median(times[key][clip]) for key in times]
            name = os.path.basename(clip) if clip == args.clip else f"{frames_of(clip)} fr"
            print(f"{name:>12} {samples:>9} " + " ".join(f"{m:>12.3f}" for m in medians))
        for key, per_clip in times.items():
            if len(per_clip) > 1:
                a, b = fit([(frames_of(c) * AFFECTED_FAPS, statistics.median(ts))
                            for c, ts in per_clip.items()])
                print(f"{key[0]}/{key[1]}: fit {a:.3f} s + {b * 1e9:.0f} ns a sample (text I/O in)")
        for label, _ in binaries:
            real = {b: statistics.median(times[(label, b)][args.clip]) for b in BACKENDS}
            fixed = real["vulkan"] - real["cpu"]
            crossover = fixed / ((args.cpu_ns - args.vulkan_ns) * 1e-9)
            print(f"{label}: on {os.path.basename(args.clip)} vulkan/cpu {real['vulkan'] / real['cpu']:.2f}"
                  f", auto/cpu {real['auto'] / real['cpu']:.2f}; vulkan fixed {fixed:.3f} s;"
                  f" crossover {crossover / 1e6:.1f} M samples")
    return 0


if __name__ == "__main__":
    sys.exit(main())
