#!/usr/bin/env python3
"""An independent implementation of the parameter-set designs, written from docs/datasets.md alone
(plain Python, no numpy). Prints the FNV-1a fingerprint of the sets for each case given on the
command line as KIND:COUNT:SEED:RANGES[:CLIP], RANGES being four LO/HI pairs joined by commas
(e.g. sobol:1000:20020721:-1/1,-1/1,-1/1,-1/1:beg); design_test.cpp compares them with the C++."""
import struct
import sys
from fractions import Fraction

M64 = (1 << 64) - 1
GAMMA = 0x9E3779B97F4A7C15


def mix64(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
    return z ^ (z >> 31)


class Stream:
    def __init__(self, key):
        self.base = mix64(key)

    def at(self, n):
        return mix64((self.base + (n + 1) * GAMMA) & M64)

    def child(self, label):
        return Stream(self.at(label))


def bounded(stream, counter, bound):
    threshold = ((1 << 64) - bound) % bound
    while True:
        r = stream.at(counter)
        counter += 1
        if r >= threshold:
            return r % bound, counter


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for byte in data:
        h = ((h ^ byte) * 0x100000001B3) & M64
    return h


# (degree s, coefficients a, initial m) for dimensions 2..4; dimension 1 has every m_k = 1.
JOE_KUO = [(1, 0, [1]), (2, 1, [1, 3]), (3, 1, [1, 3, 1])]


def directions(dim):
    if dim == 0:
        return [1 << (31 - k) for k in range(32)]
    s, a, m = JOE_KUO[dim - 1]
    v = [m[k] << (31 - k) for k in range(s)]
    for k in range(s, 32):
        x = v[k - s] ^ (v[k - s] >> s)
        for i in range(1, s):
            if (a >> (s - 1 - i)) & 1:
                x ^= v[k - i]
        v.append(x)
    return v


def sobol_axis(count, dim, scramble):
    v = directions(dim)
    unit = []
    for i in range(count):
        gray, y = i ^ (i >> 1), 0
        for k in range(32):
            if (gray >> k) & 1:
                y ^= v[k]
        flips = 0
        for j in range(32):
            node = (1 << j) | (y >> (32 - j))
            flips |= (scramble.at(node) >> 63) << (31 - j)
        unit.append(Fraction(y ^ flips, 1 << 32))
    return unit


def latin_axis(count, permutation, jitter):
    strata, counter = list(range(count)), 0
    for j in range(count - 1, 0, -1):
        k, counter = bounded(permutation, counter, j + 1)
        strata[j], strata[k] = strata[k], strata[j]
    # The sum is exact; the quotient is one double division, rounded to nearest.
    return [Fraction(float(Fraction(strata[i] * (1 << 24) + (jitter.at(i) >> 40), count << 24)))
            for i in range(count)]


def uniform_axis(count, stream):
    return [Fraction(stream.at(i) >> 32, 1 << 32) for i in range(count)]


def unit_axis(kind, count, key, d):
    design = Stream(key)
    if kind == "sobol":
        return sobol_axis(count, d, design.child(12 + d))
    if kind == "lhs":
        return latin_axis(count, design.child(4 + d), design.child(8 + d))
    return uniform_axis(count, design.child(d))


def to_float32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def map_to_range(unit, lo, hi):
    width = float(Fraction(hi) - Fraction(lo))  # one double subtraction
    value = to_float32(float(Fraction(width) * unit + Fraction(lo)))  # fma, then float
    return min(max(value, lo), hi)


def draw(kind, count, seed, ranges, clip):
    key = seed if clip is None else Stream(seed).at(fnv1a64(clip.encode()))
    sets = [[0.0] * 4 for _ in range(count)]
    for d, (lo, hi) in enumerate(ranges):
        axis = [lo] * count if lo == hi else [map_to_range(u, lo, hi)
                                              for u in unit_axis(kind, count, key, d)]
        for i in range(count):
            sets[i][d] = axis[i]
    return sets


def main():
    for case in sys.argv[1:]:
        kind, count, seed, ranges, *clip = case.split(":")
        pairs = [tuple(to_float32(float(x)) for x in r.split("/")) for r in ranges.split(",")]
        sets = draw(kind, int(count), int(seed), pairs, clip[0] if clip else None)
        data = b"".join(struct.pack("<4f", *s) for s in sets)
        print("%016x" % fnv1a64(data))


if __name__ == "__main__":
    main()
