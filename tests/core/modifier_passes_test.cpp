// The CPU reference's fast passes against their definitions, bit for bit: the box passes run the
// frames away from the clip's edges in vector lanes, and analyze takes its window maxima three
// comparisons a frame (core_cpu/modifier.cpp); each must give exactly the plain loop's bits, at
// every length, tap spacing and radius, signed zeros included.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "core_cpu/modifier.h"

namespace facemote {
namespace {

// The passes as first written: every output the mean of four clamped taps, summed from 0.
std::vector<double> clampedTaps(std::span<const double> in, const std::array<long, 4>& taps) {
  const long last = static_cast<long>(in.size()) - 1;
  std::vector<double> out(in.size());
  for (long f = 0; f <= last; ++f) {
    double sum = 0;
    for (long t : taps) sum += in[std::clamp(f + t, 0L, last)];
    out[f] = sum / kBoxWindow;
  }
  return out;
}

// analyze as first written: each window's maximum by a loop over it, clipped to the clip.
Envelope plainAnalyze(std::span<const double> y, double radius, double eps) {
  const long last = static_cast<long>(y.size()) - 1;
  const auto windowMax = [&](long from, long to) {
    double m = 0;
    for (long g = std::max(from, 0L); g <= std::min(to, last); ++g) m = std::max(m, std::abs(y[g]));
    return m;
  };
  const long r0 = static_cast<long>(std::floor(radius));
  const double phi = radius - static_cast<double>(r0);
  Envelope env{std::vector<double>(y.size()), std::vector<double>(y.size())};
  for (long f = 0; f <= last; ++f) {
    const double inner = windowMax(f - r0, f + r0);
    const double outer =
        std::max({inner, windowMax(f - r0 - 1, f - r0 - 1), windowMax(f + r0 + 1, f + r0 + 1)});
    const double e = (1.0 - phi) * inner + phi * outer;
    env.peak[f] = e;
    env.gate[f] = eps > 0 ? std::clamp((e - eps) / eps, 0.0, 1.0) : 0.0;
  }
  return env;
}

bool sameBits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Values of every sign and scale, signed zeros and runs of equal values among them.
std::vector<double> signal(std::size_t frames, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> y(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    switch (random() % 6) {
      case 0:
        y[f] = -0.0;
        break;
      case 1:
        y[f] = 0.0;
        break;
      case 2:
        y[f] = f > 0 ? y[f - 1] : 1.0;
        break;
      default:
        y[f] = unit(random) * std::pow(10.0, static_cast<int>(random() % 9) - 3);
    }
  }
  return y;
}

const std::vector<std::size_t> kLengths{0, 1, 2, 3, 4, 5, 7, 8, 9, 16, 33, 100, 1001};

TEST(ModifierPasses, TheBoxPassesAreTheClampedLoopsBitForBit) {
  for (const std::size_t frames : kLengths) {
    const std::vector<double> y = signal(frames, static_cast<unsigned>(frames));
    std::vector<double> out(frames);
    for (const int pass : {0, 1}) {
      boxPass(y, out, pass);
      const long first = pass == 0 ? -2 : -1;
      EXPECT_TRUE(sameBits(out, clampedTaps(y, {first, first + 1, first + 2, first + 3})))
          << frames << " frames, pass " << pass;
    }
    for (const int stride : {4, 16, 64, 256, 1024}) {
      spreadBoxPass(y, out, stride);
      const long h = stride / 2;
      EXPECT_TRUE(sameBits(out, clampedTaps(y, {-3 * h, -h, h, 3 * h})))
          << frames << " frames, stride " << stride;
    }
  }
}

TEST(ModifierPasses, AnalyzeIsThePlainWindowLoopBitForBit) {
  for (const std::size_t frames : kLengths) {
    const std::vector<double> y = signal(frames, 1000 + static_cast<unsigned>(frames));
    const double n = static_cast<double>(frames);
    for (const double radius : {0.0, 0.3, 1.0, 2.5, 7.9, n - 1.5, n, n + 0.5, n + 7.0, 1e4}) {
      if (radius < 0) continue;
      for (const double eps : {0.0, 0.05}) {
        const Envelope fast = analyze(y, radius, eps);
        const Envelope plain = plainAnalyze(y, radius, eps);
        EXPECT_TRUE(sameBits(fast.peak, plain.peak)) << frames << " frames, radius " << radius;
        EXPECT_TRUE(sameBits(fast.gate, plain.gate)) << frames << " frames, radius " << radius;
      }
    }
  }
}

}  // namespace
}  // namespace facemote
