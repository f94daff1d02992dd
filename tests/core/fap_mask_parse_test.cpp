// The FAP reader's mask lines: the plain path reads a line of single digits and spaces four
// entries (8 bytes) at a time, and must give every bit the entries spell, at every position, and
// refuse or hand to the general path every line it does not take (docs/fap-format.md).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "tests/core/error_support.h"

namespace facemote {
namespace {

using Masks = std::vector<std::vector<bool>>;  // frames x kFapCount

std::string maskLine(const std::vector<bool>& mask, char separator = ' ') {
  std::string line;
  for (int k = 0; k < kFapCount; ++k) {
    if (k > 0) line += separator;
    line += mask[k] ? '1' : '0';
  }
  return line;
}

// A clip of `masks.size()` frames: each frame's mask line as given by `line`, its value line
// the frame number and 7 for each masked-in value (FAP 1's 4 fields and FAP 2's 6 included).
std::string clipText(const Masks& masks, const std::vector<std::string>& lines) {
  std::string text = "2.1 masks 25 " + std::to_string(masks.size()) + "\n";
  for (std::size_t f = 0; f < masks.size(); ++f) {
    text += lines[f] + "\n" + std::to_string(f);
    for (int k = 0; k < kFapCount; ++k) {
      const int fields = k == 0 ? kVisemeFields : (k == 1 ? kExpressionFields : 1);
      for (int i = 0; masks[f][k] && i < fields; ++i) text += " 7";
    }
    text += "\n";
  }
  return text;
}

// Every FAP's entry 0 and 1 with every pattern of its neighbours: random masks, plus the all-0,
// all-1 and alternating ones.
Masks someMasks() {
  Masks masks{std::vector<bool>(kFapCount, false), std::vector<bool>(kFapCount, true)};
  for (int phase = 0; phase < 2; ++phase) {
    std::vector<bool> mask(kFapCount);
    for (int k = 0; k < kFapCount; ++k) mask[k] = (k + phase) % 2 == 0;
    masks.push_back(mask);
  }
  std::mt19937 random(68);
  for (int i = 0; i < 2000; ++i) {
    std::vector<bool> mask(kFapCount);
    for (int k = 0; k < kFapCount; ++k) mask[k] = random() % 2 == 1;
    masks.push_back(mask);
  }
  return masks;
}

void expectMasks(const Clip& clip, const Masks& masks) {
  ASSERT_EQ(clip.frames, static_cast<int>(masks.size()));
  for (int f = 0; f < clip.frames; ++f) {
    for (int fap = 1; fap <= kFapCount; ++fap)
      ASSERT_EQ(clip.masked(f, fap), masks[f][fap - 1]) << "frame " << f << ", FAP " << fap;
  }
}

TEST(FapMaskParse, EveryEntryReadAsItsDigit) {
  const Masks masks = someMasks();
  std::vector<std::string> plain, tabs;
  for (const std::vector<bool>& mask : masks) {
    plain.push_back(maskLine(mask));
    tabs.push_back(maskLine(mask, '\t'));  // the general path
  }
  expectMasks(parseFap(clipText(masks, plain), "plain.fap"), masks);
  expectMasks(parseFap(clipText(masks, tabs), "tabs.fap"), masks);
}

// A line the plain path reads but for one byte: a digit other than 0 or 1 in each entry is
// refused naming the entry's FAP; a tab for each space is read as the plain line is (the general
// path); anything else for a space merges two entries and is refused, naming the count.
TEST(FapMaskParse, EachByteOfALineCheckedWhereverItIs) {
  const Masks masks = someMasks();
  const std::vector<bool>& mask = masks[7];
  const std::string line = maskLine(mask);
  ASSERT_EQ(line.size(), 2u * kFapCount - 1);
  for (std::size_t i = 0; i < line.size(); ++i) {
    std::string changed = line;
    const std::string at = "byte " + std::to_string(i);
    if (i % 2 == 0) {
      changed[i] = '2';
      const std::string error =
          test::inputErrorOf([&] { parseFap(clipText({mask}, {changed}), "bad.fap"); });
      EXPECT_NE(error.find("bad.fap:2: expected mask entry 0 or 1 for FAP " +
                           std::to_string(i / 2 + 1) + ", found \"2\""),
                std::string::npos)
          << at << ": " << error;
      continue;
    }
    changed[i] = '\t';
    expectMasks(parseFap(clipText({mask}, {changed}), "tab.fap"), {mask});
    changed[i] = 'x';
    const std::string error =
        test::inputErrorOf([&] { parseFap(clipText({mask}, {changed}), "bad.fap"); });
    EXPECT_NE(error.find("bad.fap:2: expected a mask of 68 entries"), std::string::npos)
        << at << ": " << error;
  }
}

// Greta's 69th entry, which must be 0, after the 68 the plain path reads.
TEST(FapMaskParse, GretasLastEntryAfterThePlainOnes) {
  const Masks masks = someMasks();
  const std::vector<bool>& mask = masks[9];
  const Clip greta = parseFap(clipText({mask}, {maskLine(mask) + " 0"}), "greta.fap");
  expectMasks(greta, {mask});
  EXPECT_EQ(greta.dialect.maskWidth, kFapCount + 1);
  const std::string error =
      test::inputErrorOf([&] { parseFap(clipText({mask}, {maskLine(mask) + " 1"}), "g.fap"); });
  EXPECT_NE(error.find("g.fap:2: expected the 69th mask entry to be 0, found \"1\""),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace facemote
