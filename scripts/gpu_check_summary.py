#!/usr/bin/env python3
"""The summary scripts/gpu_check.sh prints: W1 and W2 in samples/s, named by device, with their
fractions of the device's best measured copy bandwidth and of its nominal memory bandwidth.

  gpu_check_summary.py [--nominal-gbps G] DIR

DIR holds modifier.txt / modifier.json (facemote_bench_modifier) and, unless --quick skipped
it, copy.json (facemote_bench_copy); the best copy is the fastest of either's copy benchmarks. Bandwidths count bytes read + written; a workload's bytes are the bench's
8-byte model (one float read and one written a sample, docs/performance.md). Exit 1 when a
result is missing."""
import argparse
import json
import re
import sys
from pathlib import Path

# Nominal memory bandwidth in GB/s by device name (vendor data sheets); first match wins, so the
# more specific names come first. --nominal-gbps overrides it.
NOMINAL_GBPS = [
    (r"H200", 4800.0),
    (r"H100.*NVL", 3900.0),
    (r"H100.*PCIe", 2000.0),
    (r"H100", 3350.0),  # SXM5, HBM3 ("NVIDIA H100 80GB HBM3")
    (r"A100.*80GB.*PCIe", 1935.0),
    (r"A100.*80GB", 2039.0),
    (r"A100", 1555.0),
    (r"L40S", 864.0),
    (r"L4\b", 300.0),
]


def nominal_for(device: str):
    for pattern, gbps in NOMINAL_GBPS:
        if re.search(pattern, device):
            return gbps
    return None


def load(path: Path):
    try:
        return json.loads(path.read_text())["benchmarks"]
    except (OSError, ValueError, KeyError) as e:
        print(f"gpu_check_summary: cannot read {path}: {e}", file=sys.stderr)
        return None


def device_name(text_path: Path) -> str:
    try:
        for line in text_path.read_text().splitlines():
            m = re.match(r"device \[\d+\] (.*?), driver", line)
            if m:
                return m.group(1)
    except OSError:
        pass
    return "unknown device"


def workload(benchmarks, backend: str, name: str):
    for b in benchmarks:
        if b["name"].startswith(f"modifier/{backend}/{name}/"):
            return b
    return None


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--nominal-gbps", type=float, default=0.0)
    parser.add_argument("dir", type=Path)
    args = parser.parse_args()
    modifier = load(args.dir / "modifier.json")
    if modifier is None:
        return 1
    # facemote_bench_copy's copies (skipped by --quick) and the modifier benchmark's own.
    copy = load(args.dir / "copy.json") if (args.dir / "copy.json").exists() else []
    device = device_name(args.dir / "modifier.txt")
    copies = [b for b in (copy or []) + modifier
              if b["name"].startswith("copy/") and "memcpy" not in b["name"]]
    best = max(copies, key=lambda b: b.get("bytes_per_second", 0), default=None)
    nominal = args.nominal_gbps or nominal_for(device)
    print(f"device: {device}")
    if best:
        print(f"best copy: {best['bytes_per_second'] / 1e9:.2f} GB/s ({best['name']})")
    print(f"nominal memory bandwidth: " + (f"{nominal:.0f} GB/s" if nominal else
                                          "unknown (pass --nominal-gbps)"))
    status = 0 if best else 1
    for name in ("W1", "W2"):
        vk = workload(modifier, "vulkan", name)
        cpu = workload(modifier, "cpu", name)
        if vk is None:
            print(f"{name}: no Vulkan result")
            status = 1
            continue
        rate = vk["samples_per_second"]
        bytes_per_second = 8 * rate
        line = f"{name}: {rate / 1e6:.0f} M samples/s ({bytes_per_second / 1e9:.1f} GB/s, 8-byte model)"
        if cpu:
            line += f", {rate / cpu['samples_per_second']:.2f}x the CPU reference"
        if best:
            line += f", {bytes_per_second / best['bytes_per_second']:.2f} of the best copy"
        if nominal:
            line += f", {bytes_per_second / (nominal * 1e9):.3f} of nominal"
        print(line)
    return status


if __name__ == "__main__":
    sys.exit(main())
