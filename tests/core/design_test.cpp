// Parameter-set designs: the generator's published test vectors, the Sobol' construction, the
// stratification and discrepancy a user relies on, ranges, per-clip independence, and fingerprints
// that pin every value bit for bit.
#include "core_cpu/design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core_cpu/counter_hash.h"
#include "core_cpu/sobol.h"
#include "tests/core/python_support.h"

namespace facemote {
namespace {

constexpr std::array<DesignKind, 3> kKinds{DesignKind::kSobol, DesignKind::kLatinHypercube,
                                           DesignKind::kUniform};
constexpr std::array<float Effort::*, 4> kFields{&Effort::space, &Effort::weight, &Effort::time,
                                                 &Effort::flow};

using UnitPoints = std::vector<std::array<double, 4>>;

UnitPoints unitPoints(DesignKind kind, std::size_t count, std::uint64_t key) {
  UnitPoints points(count);
  for (int d = 0; d < 4; ++d) {
    const std::vector<double> axis = drawUnitAxis(kind, count, key, d);
    for (std::size_t i = 0; i < count; ++i) points[i][d] = axis[i];
  }
  return points;
}

// True when the sorted `values` hold exactly one point in each [k/n, (k+1)/n). The bounds are
// correctly rounded divisions, so the comparison is exact for values made by one division.
bool oneInEachStratum(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const auto n = static_cast<double>(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!(values[k] >= k / n && values[k] < (k + 1) / n)) return false;
  }
  return true;
}

TEST(DesignGenerator, MatchesSplitMixAndFnvTestVectors) {
  // SplitMix64 seeded with 0 (Vigna's reference), and FNV-1a 64 of "" and "a".
  EXPECT_EQ(mix64(1 * kGoldenGamma), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(mix64(2 * kGoldenGamma), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(mix64(3 * kGoldenGamma), 0x06C45D188009454Full);
  EXPECT_EQ(CounterStream(0).at(0), mix64(mix64(0) + kGoldenGamma));
  EXPECT_EQ(fnv1a64(""), 0xCBF29CE484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xAF63DC4C8601EC8Cull);
}

TEST(DesignGenerator, BoundedDrawsCoverTheRangeEvenly) {
  const CounterStream stream(7);
  std::uint64_t counter = 0;
  std::array<int, 6> histogram{};
  for (int i = 0; i < 60000; ++i) ++histogram.at(boundedDraw(stream, counter, 6));
  // 10,000 expected per face; 5 standard deviations of a binomial(60000, 1/6) is 456.
  for (int h : histogram) EXPECT_NEAR(h, 10000, 456);
  std::uint64_t one = 0;
  EXPECT_EQ(boundedDraw(stream, one, 1), 0u);
}

TEST(DesignSobol, MatchesThePublishedFirstPoints) {
  // The first points of Joe and Kuo's 4-D sequence (new-joe-kuo-6.21201) in Gray-code order.
  const double expected[9][4] = {
      {0, 0, 0, 0},
      {0.5, 0.5, 0.5, 0.5},
      {0.75, 0.25, 0.25, 0.25},
      {0.25, 0.75, 0.75, 0.75},
      {0.375, 0.375, 0.625, 0.875},
      {0.875, 0.875, 0.125, 0.375},
      {0.625, 0.125, 0.875, 0.625},
      {0.125, 0.625, 0.375, 0.125},
      {0.1875, 0.3125, 0.9375, 0.4375},
  };
  for (std::uint32_t i = 0; i < 9; ++i) {
    for (int d = 0; d < 4; ++d) {
      EXPECT_EQ(sobolCoordinate(i, d) * 0x1p-32, expected[i][d]) << "point " << i << " dim " << d;
    }
  }
}

// Every 1-D projection of the first 2^m points is stratified, scrambled or not, and the first two
// dimensions form a (0, m, 2)-net: one point in every dyadic box of area 2^-m.
TEST(DesignSobol, PowersOfTwoAreNetsBeforeAndAfterScrambling) {
  for (const std::uint64_t key : {0ull, 1ull, 12345ull}) {
    for (const std::size_t n : {1u, 2u, 16u, 256u, 4096u}) {
      const UnitPoints points = unitPoints(DesignKind::kSobol, n, key);
      for (int d = 0; d < 4; ++d) {
        std::vector<double> axis(n);
        for (std::size_t i = 0; i < n; ++i) axis[i] = points[i][d];
        EXPECT_TRUE(oneInEachStratum(axis)) << "n " << n << " dim " << d << " key " << key;
      }
    }
    const UnitPoints points = unitPoints(DesignKind::kSobol, 256, key);
    for (int a = 0; a <= 8; ++a) {
      std::map<std::pair<int, int>, int> boxes;
      for (const auto& p : points) ++boxes[{int(p[0] * (1 << a)), int(p[1] * (1 << (8 - a)))}];
      EXPECT_EQ(boxes.size(), 256u) << "2^" << a << " x 2^" << 8 - a << " boxes, key " << key;
    }
  }
}

TEST(DesignLatinHypercube, EveryProjectionIsStratified) {
  for (const std::uint64_t key : {0ull, 1ull, 99ull}) {
    for (const std::size_t n : {1u, 2u, 7u, 256u, 1000u, 65537u}) {
      for (int d = 0; d < 4; ++d) {
        EXPECT_TRUE(oneInEachStratum(drawUnitAxis(DesignKind::kLatinHypercube, n, key, d)))
            << "n " << n << " dim " << d << " key " << key;
      }
    }
  }
}

// The mapping to a range is monotonic, so the drawn parameter values stay between the mapped
// stratum bounds: one value per stratum of [lo, hi] as a user sees it.
TEST(DesignLatinHypercube, MappedValuesStayInTheirStrata) {
  Design design{DesignKind::kLatinHypercube, 500, 3, {}};
  design.ranges[1] = {-0.3f, 0.8f};
  const std::vector<Effort> sets = drawDesign(design);
  std::vector<float> weights;
  for (const Effort& set : sets) weights.push_back(set.weight);
  std::sort(weights.begin(), weights.end());
  for (std::size_t k = 0; k < weights.size(); ++k) {
    EXPECT_GE(weights[k], mapToRange(k / 500.0, design.ranges[1])) << k;
    EXPECT_LE(weights[k], mapToRange((k + 1) / 500.0, design.ranges[1])) << k;
  }
}

// Hickernell's centred L2 discrepancy, squared (Math. Comp. 67, 1998, eq. 5.1b).
double centredL2DiscrepancySquared(const UnitPoints& points) {
  const auto n = static_cast<double>(points.size());
  double single = 0;
  double pairs = 0;
  for (const auto& x : points) {
    double product = 1;
    for (double xk : x) product *= 1 + 0.5 * std::abs(xk - 0.5) - 0.5 * (xk - 0.5) * (xk - 0.5);
    single += product;
    for (const auto& y : points) {
      double pair = 1;
      for (int k = 0; k < 4; ++k) {
        pair *= 1 + 0.5 * std::abs(x[k] - 0.5) + 0.5 * std::abs(y[k] - 0.5) -
                0.5 * std::abs(x[k] - y[k]);
      }
      pairs += pair;
    }
  }
  return std::pow(13.0 / 12.0, 4) - 2 / n * single + pairs / (n * n);
}

// For 256 points in 4-D, seed by seed: scrambled Sobol' below a Latin hypercube below i.i.d.
// uniform draws. Prints the means over the seeds (docs/datasets.md quotes them).
TEST(DesignDiscrepancy, SobolIsMoreEvenThanLatinHypercubeAndUniformDraws) {
  std::array<double, 3> sums{};
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    std::array<double, 3> d{};
    for (int k = 0; k < 3; ++k)
      d[k] = centredL2DiscrepancySquared(unitPoints(kKinds[k], 256, seed));
    const auto [sobol, lhs, uniform] = d;
    EXPECT_GT(sobol, 0) << "seed " << seed;
    EXPECT_LT(sobol, uniform) << "seed " << seed;
    EXPECT_LT(sobol, lhs) << "seed " << seed;
    EXPECT_LT(lhs, uniform) << "seed " << seed;
    for (int k = 0; k < 3; ++k) sums[k] += d[k];
  }
  std::printf(
      "centred L2 discrepancy^2, N = 256, mean of seeds 1-8: sobol %.2g lhs %.2g uniform %.2g\n",
      sums[0] / 8, sums[1] / 8, sums[2] / 8);
}

TEST(DesignRanges, FixedValuesAreExactAndBoundsHold) {
  Design design{DesignKind::kSobol, 777, 5, {}};
  design.ranges = {{{-0.5f, 0.25f}, {0.3f, 0.3f}, {0.0f, 1.0f}, {-1.0f, -0.999f}}};
  for (DesignKind kind : kKinds) {
    design.kind = kind;
    for (const Effort& set : drawDesign(design)) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(set.weight), std::bit_cast<std::uint32_t>(0.3f));
      for (int d = 0; d < 4; ++d) {
        EXPECT_GE(set.*kFields[d], design.ranges[d].lo) << designName(kind) << " dim " << d;
        EXPECT_LE(set.*kFields[d], design.ranges[d].hi) << designName(kind) << " dim " << d;
      }
    }
  }
  EXPECT_EQ(mapToRange(1 - 0x1p-32, {-1.0f, 1.0f}), 1.0f);  // the largest unit value rounds to hi
  EXPECT_EQ(mapToRange(0.0, {-0.25f, 1.0f}), -0.25f);
  EXPECT_THROW(drawUnitAxis(DesignKind::kUniform, 10, 0, 4), std::invalid_argument);
}

// Each parameter draws from its own streams: fixing or narrowing one never moves another.
TEST(DesignRanges, OneParameterNeverMovesAnother) {
  for (DesignKind kind : kKinds) {
    Design full{kind, 300, 11, {}};
    Design narrowed = full;
    narrowed.ranges[0] = {0.1f, 0.1f};
    narrowed.ranges[2] = {-0.5f, 0.5f};
    const std::vector<Effort> a = drawDesign(full);
    const std::vector<Effort> b = drawDesign(narrowed);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].weight, b[i].weight) << designName(kind) << " set " << i;
      EXPECT_EQ(a[i].flow, b[i].flow) << designName(kind) << " set " << i;
      EXPECT_EQ(b[i].space, 0.1f);
    }
  }
}

// Sobol' and uniform points do not depend on the count, so a larger count extends a design.
TEST(DesignRanges, SobolAndUniformExtendWithTheCount) {
  for (DesignKind kind : {DesignKind::kSobol, DesignKind::kUniform}) {
    const std::vector<Effort> small = drawDesign({kind, 100, 4, {}});
    const std::vector<Effort> large = drawDesign({kind, 1000, 4, {}});
    EXPECT_TRUE(std::equal(small.begin(), small.end(), large.begin())) << designName(kind);
  }
}

TEST(DesignPerClip, DrawsDependOnlyOnTheClipName) {
  const Design design{DesignKind::kSobol, 64, 2002, {}};
  auto drawAll = [&](const std::vector<std::string>& names) {
    std::map<std::string, std::vector<Effort>> draws;
    for (const std::string& name : names) draws[name] = drawClipDesign(design, name);
    return draws;
  };
  auto first = drawAll({"beg", "mid", "end"});
  auto second = drawAll({"extra", "end", "beg", "new/clip"});
  EXPECT_EQ(first["beg"], second["beg"]);
  EXPECT_EQ(first["end"], second["end"]);
  EXPECT_NE(first["beg"], first["end"]);
  EXPECT_NE(first["beg"], drawDesign(design));
  EXPECT_NE(drawClipDesign(design, "beg"), drawClipDesign({design.kind, 64, 2003, {}}, "beg"));
  EXPECT_EQ(clipDesignKey(2002, "beg"), CounterStream(2002).at(fnv1a64("beg")));
}

// The shortest decimal that reads back as `value`.
std::string shortest(float value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, end);
}

// FNV-1a 64 of the sets' float bits, little-endian, space..flow in set order.
std::uint64_t fingerprint(const std::vector<Effort>& sets) {
  std::string bytes;
  for (const Effort& set : sets) {
    for (auto field : kFields) {
      const auto bits = std::bit_cast<std::uint32_t>(set.*field);
      for (int b = 0; b < 32; b += 8) bytes.push_back(static_cast<char>((bits >> b) & 0xFF));
    }
  }
  return fnv1a64(bytes);
}

// The fingerprinted cases: every design over the default box, over a narrowed box with one
// parameter fixed, and as one clip's own design, each 1000 sets at one seed.
struct FingerprintCase {
  DesignKind kind;
  bool narrow;
  const char* clip;  // nullptr: the shared design
  std::uint64_t expected;
};
constexpr ParameterRanges kNarrowRanges{
    {{-0.5f, 0.5f}, {0.25f, 0.25f}, {0.0f, 1.0f}, {-1.0f, -0.2f}}};
constexpr std::uint64_t kFingerprintSeed = 20020721;
constexpr FingerprintCase kFingerprints[] = {
    {DesignKind::kSobol, false, nullptr, 0x073970221AC33966ull},
    {DesignKind::kSobol, true, nullptr, 0xCC66294B5B0A5295ull},
    {DesignKind::kSobol, false, "beg", 0xA782654A568DAB91ull},
    {DesignKind::kLatinHypercube, false, nullptr, 0x6654B2E68433446Dull},
    {DesignKind::kLatinHypercube, true, nullptr, 0x087D26C8EA969FD1ull},
    {DesignKind::kLatinHypercube, false, "beg", 0x1083F20B0B485AF3ull},
    {DesignKind::kUniform, false, nullptr, 0xB463D9624306ACD2ull},
    {DesignKind::kUniform, true, nullptr, 0xF9006C24AF3413BDull},
    {DesignKind::kUniform, false, "beg", 0x2EB50D142797A6C3ull},
};

std::uint64_t drawFingerprint(const FingerprintCase& c) {
  const Design design{c.kind, 1000, kFingerprintSeed, c.narrow ? kNarrowRanges : ParameterRanges{}};
  return fingerprint(c.clip ? drawClipDesign(design, c.clip) : drawDesign(design));
}

// These pin the exact parameter sets users get. A change here changes every user's dataset for
// the same command: it needs a new design name or version and a note in docs/datasets.md, never
// just new numbers pasted in.
TEST(DesignFingerprint, FirstThousandSetsArePinned) {
  for (const FingerprintCase& c : kFingerprints) {
    const std::uint64_t actual = drawFingerprint(c);
    EXPECT_EQ(actual, c.expected) << designName(c.kind) << (c.narrow ? " narrow" : "")
                                  << (c.clip ? " clip " : "") << (c.clip ? c.clip : "") << ": 0x"
                                  << std::hex << actual;
  }
}

// tests/core/design_reference.py implements docs/datasets.md in plain Python, exact rational
// arithmetic standing in for the double operations: it must print the same fingerprints, which
// shows the document is enough to reproduce the sets.
TEST(DesignFingerprint, AnIndependentImplementationOfTheDocsAgrees) {
  std::string command = test::python3() + " " + test::sourcePath("tests/core/design_reference.py");
  std::string expected;
  for (const FingerprintCase& c : kFingerprints) {
    const ParameterRanges ranges = c.narrow ? kNarrowRanges : ParameterRanges{};
    command +=
        " " + std::string(designName(c.kind)) + ":1000:" + std::to_string(kFingerprintSeed) + ":";
    for (int d = 0; d < 4; ++d) {
      command += (d ? "," : "") + shortest(ranges[d].lo) + "/" + shortest(ranges[d].hi);
    }
    if (c.clip) command += std::string(":") + c.clip;
    char line[32];
    std::snprintf(line, sizeof line, "%016llx\n",
                  static_cast<unsigned long long>(drawFingerprint(c)));
    expected += line;
  }
  const test::CommandResult result = test::runCommand(command);
  EXPECT_EQ(result.status, 0) << command;
  EXPECT_EQ(result.output, expected) << command;
}

}  // namespace
}  // namespace facemote
