// The FAP reader's values: an integer token of at most 15 digits is read without from_chars, and
// must give exactly what from_chars and the float rounding give (docs/fap-format.md): every
// value below is compared bit for bit with that reference, signed zeros included.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

// What the reader gave before the integer path: from_chars to a double (a leading '+' dropped),
// then rounded to float.
float referenceValue(std::string token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.erase(0, 1);
  double value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  EXPECT_TRUE(ec == std::errc() && end == token.data() + token.size()) << token;
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(std::clamp(value, -kMax, kMax));
}

// Integer tokens of 1 to 18 digits (past the 15 the fast path takes), with '-', '+' and leading
// zeros, the edges, and decimals beside them.
std::vector<std::string> valueTokens() {
  std::vector<std::string> tokens{"0",
                                  "-0",
                                  "+0",
                                  "00",
                                  "-000",
                                  "7",
                                  "+7",
                                  "-7",
                                  "0012",
                                  "1.5",
                                  "-2e3",
                                  "16777217",
                                  "-16777217",
                                  "999999999999999",
                                  "-999999999999999",
                                  "1000000000000000",
                                  "9007199254740993",
                                  "123456789012345678"};
  std::mt19937_64 random(11);
  for (int i = 0; i < 3000; ++i) {
    std::string token = random() % 3 == 0 ? "-" : (random() % 5 == 0 ? "+" : "");
    const int digits = 1 + static_cast<int>(random() % 18);
    for (int d = 0; d < digits; ++d) token += static_cast<char>('0' + random() % 10);
    tokens.push_back(token);
  }
  return tokens;
}

TEST(FapValueParse, IntegersReadExactlyAsFromCharsWouldGiveThem) {
  const std::vector<std::string> tokens = valueTokens();
  std::string mask;
  for (int fap = 1; fap <= kFapCount; ++fap) mask += fap == 3 ? "1 " : "0 ";
  mask.back() = '\n';
  std::string text = "2.1 values 25 " + std::to_string(tokens.size()) + "\n";
  for (std::size_t f = 0; f < tokens.size(); ++f)
    text += mask + std::to_string(f) + " " + tokens[f] + "\n";
  const Clip clip = parseFap(text, "values.fap");
  ASSERT_EQ(clip.frames, static_cast<int>(tokens.size()));
  for (std::size_t f = 0; f < tokens.size(); ++f) {
    const float got = clip.value(static_cast<int>(f), 3);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(got),
              std::bit_cast<std::uint32_t>(referenceValue(tokens[f])))
        << "token " << tokens[f] << " read as " << got;
  }
}

// `text` with every mask line's entries separated by tabs and a '+' before every value line's
// frame number: nothing the reader's plain-line paths take, so every line goes the general way.
std::string generalPathText(const std::string& text) {
  std::string out;
  std::size_t content = 0;  // content lines so far: the header, then mask and value lines
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, end - start);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') {
      if (content > 0 && content % 2 == 1) std::replace(line.begin(), line.end(), ' ', '\t');
      if (content > 0 && content % 2 == 0) line.insert(first, "+");
      ++content;
    }
    out += line + (end < text.size() ? "\n" : "");
    start = end + 1;
  }
  return out;
}

// The plain-line paths (a mask of single digits and spaces, a value line of small integers) read
// every shared clip exactly as the general path does.
TEST(FapValueParse, PlainLinesReadAsTheGeneralPathReadsThem) {
  std::vector<std::string> paths = test::realClips();
  for (const char* name :
       {"decimal-values-2997fps.fap", "greta-69mask.fap", "high-level-and-comments.fap"}) {
    paths.push_back(test::sharedDataDir() + "/dialects/" + name);
  }
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(in) << path;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const Clip plain = parseFap(text, path);
    const Clip general = parseFap(generalPathText(text), path);
    ASSERT_GT(plain.frames, 0) << path;
    EXPECT_EQ(plain.frames, general.frames) << path;
    EXPECT_EQ(plain.mask, general.mask) << path;
    EXPECT_EQ(plain.values, general.values) << path;
    EXPECT_EQ(plain.visemes, general.visemes) << path;
    EXPECT_EQ(plain.expressions, general.expressions) << path;
    EXPECT_EQ(plain.dialect.maskWidth, general.dialect.maskWidth) << path;
  }
}

}  // namespace
}  // namespace facemote
