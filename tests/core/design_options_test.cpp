// The design options as a user types them: ranges, counts, seeds and design names, each bad value
// refused with a message that names the option and the text, ready for the CLI to print.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>

#include "core_cpu/design.h"
#include "tests/core/error_support.h"

namespace facemote {
namespace {

using test::inputErrorOf;

std::string rangeError(const std::string& text) {
  return inputErrorOf([&] { parseParameterRange(text, "--space"); });
}

TEST(DesignOptions, RangesAndSingleValues) {
  EXPECT_EQ(parseParameterRange("-1:1", "--space"), (ParameterRange{-1, 1}));
  EXPECT_EQ(parseParameterRange("+0.25:0.5", "--space"), (ParameterRange{0.25f, 0.5f}));
  EXPECT_EQ(parseParameterRange(" -0.5 : 0 ", "--space"), (ParameterRange{-0.5f, 0}));
  EXPECT_EQ(parseParameterRange("0.3", "--space"), (ParameterRange{0.3f, 0.3f}));
  EXPECT_EQ(parseParameterRange("0.2:0.2", "--space"), (ParameterRange{0.2f, 0.2f}));
  const ParameterRange zero = parseParameterRange("-0", "--space");
  EXPECT_EQ(std::bit_cast<std::uint32_t>(zero.lo), 0u);  // -0 reads as +0
  EXPECT_EQ(ParameterRange{}, (ParameterRange{-1, 1}));  // the default
}

TEST(DesignOptions, BadRangesNameTheOptionAndTheText) {
  EXPECT_EQ(rangeError("0.5:-0.5"), "--space: '0.5:-0.5' has LO greater than HI");
  EXPECT_EQ(rangeError("1.5"), "--space: '1.5' is outside [-1, 1]");
  EXPECT_EQ(rangeError("-2:0"), "--space: '-2' is outside [-1, 1]");
  EXPECT_EQ(rangeError("0:1.01"), "--space: '1.01' is outside [-1, 1]");
  EXPECT_EQ(rangeError("abc"), "--space: 'abc' is not a number");
  EXPECT_EQ(rangeError("0:x"), "--space: 'x' is not a number");
  EXPECT_EQ(rangeError(""), "--space: '' is not a number");
  EXPECT_EQ(rangeError(":"), "--space: '' is not a number");
  EXPECT_EQ(rangeError("nan"), "--space: 'nan' is not a number");
  EXPECT_EQ(rangeError("inf:1"), "--space: 'inf' is not a number");
  EXPECT_EQ(rangeError("0:1:2"), "--space: expected LO:HI or a single value, got '0:1:2'");
  EXPECT_EQ(inputErrorOf([] { parseParameterRange("2", "--flow"); }),
            "--flow: '2' is outside [-1, 1]");
}

TEST(DesignOptions, RangesBuiltInCodeAreCheckedToo) {
  EXPECT_EQ(inputErrorOf([] {
              validateRange({0.5f, -0.5f}, "--time");
            }),
            "--time: '0.5:-0.5' has LO greater than HI");
  EXPECT_EQ(inputErrorOf([] {
              validateRange({-1.5f, 0}, "--time");
            }),
            "--time: '-1.5:0' is outside [-1, 1]");
  EXPECT_EQ(inputErrorOf([] {
              validateRange({0, std::nanf("")}, "--time");
            }),
            "--time: '0:nan' is outside [-1, 1]");
  EXPECT_EQ(inputErrorOf([] { validateRange({-1, 1}, "--time"); }), "");
  Design design;
  design.ranges[3] = {0.5f, 0.25f};
  EXPECT_EQ(inputErrorOf([&] { drawDesign(design); }), "--flow: '0.5:0.25' has LO greater than HI");
  design.ranges[3] = {};
  design.count = 0;
  EXPECT_EQ(inputErrorOf([&] { drawDesign(design); }),
            "--count: expected an integer from 1 to 16777216, got 0");
  design.count = kMaxDesignSets + 1;
  EXPECT_EQ(inputErrorOf([&] { drawClipDesign(design, "beg"); }),
            "--count: expected an integer from 1 to 16777216, got 16777217");
}

TEST(DesignOptions, CountsAndSeeds) {
  EXPECT_EQ(parseDesignCount("1", "--count"), 1u);
  EXPECT_EQ(parseDesignCount("16777216", "--count"), kMaxDesignSets);
  for (const char* bad : {"0", "16777217", "-1", "+5", "1e3", "10 ", "", "ten"}) {
    EXPECT_EQ(inputErrorOf([&] { parseDesignCount(bad, "--count"); }),
              std::string("--count: expected an integer from 1 to 16777216, got '") + bad + "'");
  }
  EXPECT_EQ(parseDesignSeed("0", "--seed"), 0u);
  EXPECT_EQ(parseDesignSeed("18446744073709551615", "--seed"), UINT64_MAX);
  for (const char* bad : {"18446744073709551616", "-1", "0x10", "1.5", ""}) {
    EXPECT_EQ(inputErrorOf([&] { parseDesignSeed(bad, "--seed"); }),
              std::string("--seed: expected an integer from 0 to 18446744073709551615, got '") +
                  bad + "'");
  }
}

TEST(DesignOptions, DesignNames) {
  for (DesignKind kind : {DesignKind::kSobol, DesignKind::kLatinHypercube, DesignKind::kUniform}) {
    EXPECT_EQ(parseDesignKind(designName(kind), "--design"), kind);
  }
  EXPECT_EQ(designName(DesignKind::kLatinHypercube), "lhs");
  EXPECT_EQ(inputErrorOf([] { parseDesignKind("Sobol", "--design"); }),
            "--design: expected sobol, lhs or uniform, got 'Sobol'");
  EXPECT_EQ(inputErrorOf([] { parseDesignKind("", "--design"); }),
            "--design: expected sobol, lhs or uniform, got ''");
}

}  // namespace
}  // namespace facemote
