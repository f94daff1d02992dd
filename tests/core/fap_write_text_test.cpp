// The FAP text the writer produces, byte for byte: a crafted clip with edge values (signs, zeros,
// halves, the float range's ends, FAP 1/2 fields, mixed masks) in every dialect is pinned, and
// every value written is the decimal integer nearest it, ties away from zero, over a large set
// of floats. Speed work on the writer must leave these bytes as they are.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core_cpu/dataset_layout.h"
#include "core_cpu/fap_dialect.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/mask_widening.h"
#include "tests/core/modifier_test_support.h"

namespace facemote {
namespace {

constexpr float kMax = std::numeric_limits<float>::max();
constexpr float kDenormal = std::numeric_limits<float>::denorm_min();

// FAPs 3.. of frame 0, in order; the rest of its FAPs are masked out.
const std::vector<float> kFrame0 = {
    0.0f,           -0.0f,      0.5f,        -0.5f,      0.49999997f, -0.49999997f,
    1.5f,           -2.5f,      kDenormal,   -1e-30f,    1023.4999f,  123456.5f,
    -123456.5f,     8388607.5f, -8388607.5f, 8388608.0f, 16777217.0f, 2147483648.0f,
    -2147483904.0f, 9.99e17f,   1e18f,       -1e18f,     kMax,        -kMax};

Clip craftedClip() {
  Clip clip;
  clip.version = "2.1";
  clip.name = "pin";
  clip.fps = 25;
  clip.resize(4);
  clip.setMasked(0, 1, true);
  clip.setMasked(0, 2, true);
  clip.setViseme(0, {1, 2.5f, -0.5f, 63.49f});
  clip.setExpression(0, {6, 0.49999997f, -1.5f, 1e6f, -kMax, 0});
  for (std::size_t i = 0; i < kFrame0.size(); ++i) {
    const int fap = 3 + static_cast<int>(i);
    clip.setMasked(0, fap, true);
    clip.value(0, fap) = kFrame0[i];
  }
  // Frame 1: nothing masked in. Frame 2: every FAP, FAP 1/2 with all-zero fields. Frame 3: the
  // last FAP only.
  for (int fap = 1; fap <= kFapCount; ++fap) {
    clip.setMasked(2, fap, true);
    clip.value(2, fap) = fap < 3 ? 0.0f : static_cast<float>(fap % 7 - 3) * 100.25f;
  }
  clip.setMasked(3, kFapCount, true);
  clip.value(3, kFapCount) = -7.5f;
  return clip;
}

// A 68-entry mask line with `in` masked in, and its newline. Named apart from
// fap_bad_input_test.cpp's maskLine: a unity batch holding both resolved maskLine({}) to that one.
std::string maskLineWithNewline(const std::vector<int>& in) {
  std::string line;
  for (int fap = 1; fap <= kFapCount; ++fap) {
    line += std::find(in.begin(), in.end(), fap) != in.end() ? '1' : '0';
    line += fap < kFapCount ? ' ' : '\n';
  }
  return line;
}

std::vector<int> fapsFrom(int first, int last) {
  std::vector<int> faps;
  for (int fap = first; fap <= last; ++fap) faps.push_back(fap);
  return faps;
}

// Frame 0's values from FAP 3 on, and frame 2's from FAP 3 on (as the writer printed them before
// it wrote through a raw buffer, at 1435375).
const std::string kValues0 =
    " 0 0 1 -1 0 0 2 -3 0 0 1023 123457 -123457 8388608 -8388608 8388608 16777216 2147483648"
    " -2147483904 998999978481287168 999999984306749440 -999999984306749440"
    " 340282346638528859811704183484516925440 -340282346638528859811704183484516925440";
const std::string kValues2 =
    " 0 100 201 301 -301 -201 -100 0 100 201 301 -301 -201 -100 0 100 201 301 -301 -201 -100"
    " 0 100 201 301 -301 -201 -100 0 100 201 301 -301 -201 -100 0 100 201 301 -301 -201 -100"
    " 0 100 201 301 -301 -201 -100 0 100 201 301 -301 -201 -100 0 100 201 301 -301 -201 -100"
    " 0 100 201";

// The text of craftedClip() as the standard writes it: what every dialect but Greta's gives.
std::string standardText() {
  return "2.1 pin 25 4\n" + maskLineWithNewline(fapsFrom(1, 26)) +
         "0 1 3 -1 63 6 0 -2 1000000 -340282346638528859811704183484516925440 0" + kValues0 + "\n" +
         maskLineWithNewline({}) + "1\n" + maskLineWithNewline(fapsFrom(1, kFapCount)) +
         "2 0 0 0 0 0 0 0 0 0 0" + kValues2 + "\n" + maskLineWithNewline({kFapCount}) + "3 -8\n";
}

// Greta's: FAP 1 and 2 masked out, so their fields are not written.
std::string gretaText() {
  return "2.1 pin 25 4\n" + maskLineWithNewline(fapsFrom(3, 26)) + "0" + kValues0 + "\n" +
         maskLineWithNewline({}) + "1\n" + maskLineWithNewline(fapsFrom(3, kFapCount)) + "2" +
         kValues2 + "\n" + maskLineWithNewline({kFapCount}) + "3 -8\n";
}

TEST(FapWriteText, TheCraftedClipIsWrittenByteForByteInEveryDialect) {
  const Clip clip = craftedClip();
  EXPECT_EQ(formatFap(clip), standardText());
  for (WriteDialect dialect : {WriteDialect::kStandard, WriteDialect::kMpeg4, WriteDialect::kXface,
                               WriteDialect::kGreta}) {
    const std::string expected = dialect == WriteDialect::kGreta ? gretaText() : standardText();
    EXPECT_EQ(formatFap(clipForDialect(clip, dialect, "pin")), expected)
        << "dialect " << static_cast<int>(dialect);
  }
}

// The definition the writer must keep: the nearest integer, ties away from zero, in decimal.
std::string nearestIntegerText(float value) {
  const double rounded = std::round(static_cast<double>(value));
  char text[64];
  const auto end =
      std::abs(rounded) < 1e18
          ? std::to_chars(text, text + sizeof text, std::int64_t(rounded)).ptr
          : std::to_chars(text, text + sizeof text, rounded, std::chars_format::fixed, 0).ptr;
  return std::string(text, end);
}

// Around every half from -3000 to 3000, around 2^23 and 2^24, every power of two, and 200,000
// seeded random bit patterns (finite ones).
std::vector<float> manyFloats() {
  std::vector<float> values;
  for (int k = -3000; k <= 3000; ++k) {
    const float half = static_cast<float>(k) + 0.5f;
    values.insert(values.end(), {std::nextafter(half, -kMax), half, std::nextafter(half, kMax)});
  }
  for (float edge : {8388608.0f, 16777216.0f}) {
    for (float v = edge - 4; v <= edge + 4; v = std::nextafter(v, kMax)) {
      values.insert(values.end(), {v, -v});
    }
  }
  for (int e = -149; e <= 127; ++e) values.push_back(std::ldexp(1.0f, e));
  std::mt19937 random(20261215);
  while (values.size() < 250000) {
    const std::uint32_t bits = random();
    float v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  return values;
}

TEST(FapWriteText, EveryValueIsTheNearestIntegerTiesAwayFromZero) {
  const std::vector<float> values = manyFloats();
  Clip clip;
  clip.resize(static_cast<int>(values.size()));
  for (int f = 0; f < clip.frames; ++f) {
    clip.setMasked(f, 3, true);
    clip.value(f, 3) = values[f];
  }
  const std::string text = formatFap(clip);
  std::size_t at = text.find('\n') + 1;
  int mismatches = 0;
  for (int f = 0; f < clip.frames && mismatches < 10; ++f) {
    at = text.find('\n', at) + 1;  // past the mask line
    const std::size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    const std::string expected = std::to_string(f) + " " + nearestIntegerText(values[f]);
    if (line != expected) {
      ADD_FAILURE() << "value " << values[f] << " (frame " << f << "): wrote '" << line
                    << "', expected '" << expected << "'";
      ++mismatches;
    }
    EXPECT_EQ(fapFileValue(values[f]), static_cast<float>(std::round(double(values[f])) + 0.0));
    at = end + 1;
  }
}

// An output given by its values alone (what the FAP sink keeps of it) is written as the output
// clip is: formatFap(computed) with --masks keep, formatFap(widenMasks(input, computed)) with
// widen, on every real and generated clip under settings that spread, quicken and change nothing.
TEST(FapWriteText, AnOutputGivenByItsValuesIsWrittenAsItsClip) {
  const std::vector<Effort> settings{{0, 0, 0, 0},
                                     presetByName("free"),
                                     presetByName("indirect-sustained"),
                                     {0, 0, -0.4f, -0.6f},
                                     {0.3f, -0.7f, 0.9f, -1}};
  const Model model = test::defaultModel();
  for (const Clip& input : test::allClips()) {
    for (const Effort& effort : settings) {
      const Clip kept = modifyClip(input, effort, model);
      ASSERT_EQ(formatOutputFap(input, kept.values, false), formatFap(kept)) << input.name;
      const Clip computed = modifyClip(maskEveryAffectedFrame(input), effort, model);
      ASSERT_EQ(formatOutputFap(input, computed.values, true),
                formatFap(widenMasks(input, computed)))
          << input.name;
    }
  }
}

// The same on the crafted clip, whose values reach the float range's ends, with outputs that
// differ from it by less than, exactly and more than a written step, and beyond 2^23 and 2^31.
TEST(FapWriteText, AnOutputOfTheCraftedClipIsWrittenAsItsClip) {
  const Clip input = craftedClip();
  const std::vector<int>& affected = affectedFaps();
  Clip output = input;
  for (int f = 0; f < output.frames; ++f) {
    for (std::size_t k = 0; k < affected.size(); ++k) {
      const float step = std::array{0.0f, 0.4f, 0.5f, 1.0f, -0.5f, 1e7f, 3e9f, -kMax}[(f + k) % 8];
      const float moved = output.value(f, affected[k]) + step;
      output.value(f, affected[k]) = std::isfinite(moved) ? moved : -kMax;
    }
  }
  EXPECT_EQ(formatOutputFap(input, output.values, false), formatFap(output));
  EXPECT_EQ(formatOutputFap(input, output.values, true), formatFap(widenMasks(input, output)));
  EXPECT_EQ(formatOutputFap(input, input.values, true), formatFap(input));  // nothing differs
}

TEST(FapWriteText, AnOutputValueThatIsNotFiniteOrValuesOfAnotherSizeAreRefused) {
  const Clip input = craftedClip();
  std::vector<float> values = input.values;
  values[Clip::index(1, affectedFaps().front())] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(formatOutputFap(input, values, true), std::invalid_argument);  // it differs
  values.pop_back();
  EXPECT_THROW(formatOutputFap(input, values, false), std::invalid_argument);
}

}  // namespace
}  // namespace facemote
