// Bad FAP input is refused with an InputError naming the file, the line and what was expected;
// the tolerated variations of the dialects are read. Each case mutates one small valid text.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

// A 68-entry mask line with the given FAPs masked in.
std::string maskLine(std::initializer_list<int> maskedIn) {
  std::string mask;
  for (int fap = 1; fap <= kFapCount; ++fap) {
    bool in = std::find(maskedIn.begin(), maskedIn.end(), fap) != maskedIn.end();
    mask += (fap > 1 ? " " : "") + std::string(in ? "1" : "0");
  }
  return mask;
}

// Line 1 header; lines 2/3, 4/5, 6/7 the mask and values of frames 0, 1, 2 (FAPs 3 and 19).
std::string validText() {
  std::string mask = maskLine({3, 19});
  return "2.1 test 25 3\n" + mask + "\n0 10 20\n" + mask + "\n1 11 21\n" + mask + "\n2 12 22\n";
}

// `text` with its 1-based line `number` replaced by `replacement` (one line or several), or
// removed when there is none.
std::string withLine(const std::string& text, int number,
                     const std::optional<std::string>& replacement) {
  std::istringstream in(text);
  std::string out, line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n != number) {
      out += line + "\n";
    } else if (replacement) {
      out += *replacement + "\n";
    }
  }
  return out;
}

std::string withoutLine(const std::string& text, int number) {
  return withLine(text, number, std::nullopt);
}

// Passes when `call` throws an InputError whose message starts with `where` ("bad.fap:5: ") and
// contains `phrase`.
template <typename Call>
::testing::AssertionResult throwsInputError(Call call, const std::string& where,
                                            const std::string& phrase) {
  try {
    call();
  } catch (const InputError& e) {
    std::string msg = e.what();
    if (msg.rfind(where, 0) == 0 && msg.find(phrase) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "message \"" << msg << "\" should start with \""
                                         << where << "\" and contain \"" << phrase << "\"";
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-InputError: " << e.what();
  }
  return ::testing::AssertionFailure() << "accepted";
}

// Parsing `text` as "bad.fap" throws the InputError described.
::testing::AssertionResult rejects(const std::string& text, const std::string& where,
                                   const std::string& phrase) {
  return throwsInputError([&] { parseFap(text, "bad.fap"); }, where, phrase);
}

TEST(FapBadInput, TheValidBaseTextParses) {
  Clip clip = parseFap(validText(), "good.fap");
  EXPECT_EQ(clip.frames, 3);
  EXPECT_EQ(clip.value(2, 19), 22.0f);
}

TEST(FapBadInput, EmptyOrHeaderlessFile) {
  EXPECT_TRUE(rejects("", "bad.fap: ",
                      "expected a header \"version name fps nframes\", found an "
                      "empty file"));
  EXPECT_TRUE(rejects("# only a comment\n\n  \n", "bad.fap: ", "found only blank or comment"));
}

TEST(FapBadInput, BinaryBytes) {
  std::string nul = validText();
  nul[nul.find("0 10 20")] = '\0';
  EXPECT_TRUE(rejects(nul, "bad.fap:3: ", "expected text, found byte 0x00"));
  EXPECT_TRUE(
      rejects("\x7f"
              "ELF\x02\x01\x01",
              "bad.fap:1: ", "expected text, found byte 0x7f"));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 11 \x1b[0m"), "bad.fap:5: ", "byte 0x1b"));
}

// A byte-order mark is skipped only as the file's first bytes. After a comment line it became the
// version token, and the writer's file then began with it and failed to read back (issue 8).
TEST(FapBadInput, AByteOrderMarkAnywhereButTheVeryStart) {
  const std::string bom = "\xEF\xBB\xBF";
  const std::string phrase = "expected text, found a UTF-8 byte-order mark (EF BB BF)";
  EXPECT_TRUE(rejects("# exported\n" + bom + validText(), "bad.fap:2: ", phrase));
  EXPECT_TRUE(rejects("# exported\n" + bom + " " + validText(), "bad.fap:2: ", phrase));
  EXPECT_TRUE(rejects(bom + bom + validText(), "bad.fap:1: ", phrase));
  EXPECT_TRUE(rejects(withLine(validText(), 1, "2.1 a" + bom + "b 25 3"), "bad.fap:1: ", phrase));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 11 " + bom + "21"), "bad.fap:5: ", phrase));
  EXPECT_EQ(parseFap(bom + validText(), "good.fap").frames, 3);
}

// Numbers and the version are at most kMaxFapTokenBytes, the name kMaxFapNameBytes: what is read
// can always be written back within the reader's limits.
TEST(FapBadInput, NumbersVersionsAndNamesOverTheirBounds) {
  const std::string value128 = std::string(127, '0') + "7";
  EXPECT_EQ(parseFap(withLine(validText(), 3, "0 " + value128 + " 20"), "good.fap").value(0, 3),
            7.0f);
  EXPECT_TRUE(rejects(withLine(validText(), 3, "0 0" + value128 + " 20"), "bad.fap:3: ",
                      "expected a finite number of at most 128 bytes for FAP 3 (open_jaw), found "
                      "129 bytes"));
  EXPECT_TRUE(rejects(withLine(validText(), 1, "2.1 test 0" + value128 + " 3"),
                      "bad.fap:1: ", "expected fps as a number from 1 to 1000"));
  EXPECT_TRUE(rejects(withLine(validText(), 1, std::string(129, 'v') + " test 25 3"),
                      "bad.fap:1: ", "expected a version of at most 128 bytes, found 129"));
  const std::string name4096 = "n" + std::string(4094, ' ') + "e";
  EXPECT_EQ(parseFap(withLine(validText(), 1, "2.1 " + name4096 + " 25 3"), "good.fap").name,
            name4096);
  EXPECT_TRUE(rejects(withLine(validText(), 1, "2.1 " + name4096 + "e 25 3"),
                      "bad.fap:1: ", "expected a name of at most 4096 bytes, found 4097"));
}

TEST(FapBadInput, HeaderWithMissingFields) {
  EXPECT_TRUE(rejects(
      withLine(validText(), 1, "2.1 25 3"),
      "bad.fap:1: ", "expected a header \"version name fps nframes\" (4 or more fields), found 3"));
  EXPECT_TRUE(rejects("2.1\n", "bad.fap:1: ", "found 1"));
}

// fps is bounded (docs/fap-format.md): 1e9 made Sustained run 10^16 box passes (issue 8).
TEST(FapBadInput, HeaderFpsNotANumberFrom1To1000) {
  for (std::string fps :
       {"abc", "0", "-25", "nan", "inf", "1e999", "25fps", "0.999", "1000.001", "1e9", "1e20"}) {
    EXPECT_TRUE(rejects(withLine(validText(), 1, "2.1 test " + fps + " 3"), "bad.fap:1: ",
                        "expected fps as a number from 1 to 1000, found \"" + fps + "\""));
  }
  for (std::string fps : {"1", "1000", "29.97", "+60"}) {
    EXPECT_EQ(parseFap(withLine(validText(), 1, "2.1 test " + fps + " 3"), "ok.fap").fps,
              std::stod(fps));
  }
}

TEST(FapBadInput, HeaderFrameCountNotANonNegativeInteger) {
  for (std::string count : {"x", "-1", "3.0", "99999999999999999999"}) {
    EXPECT_TRUE(
        rejects(withLine(validText(), 1, "2.1 test 25 " + count), "bad.fap:1: ",
                "expected the frame count as a non-negative integer, found \"" + count + "\""));
  }
}

// The header's count is only a claim: refusing it must not first allocate for it.
TEST(FapBadInput, HeaderClaimingATrillionFramesFailsFastWithoutAllocating) {
  auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(rejects(withLine(validText(), 1, "2.1 test 25 1000000000000"), "bad.fap:1: ",
                      "expected 1000000000000 frames as the header declares, found 3"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(FapBadInput, TruncatedFileMissingItsLastValueLine) {
  EXPECT_TRUE(rejects(withoutLine(validText(), 7), "bad.fap:6: ",
                      "expected a value line for frame 2 after this mask line, found end of file"));
}

TEST(FapBadInput, TooFewOrTooManyValues) {
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 11"), "bad.fap:5: ",
                      "expected 2 values after the frame number for 2 masked-in FAPs, found 1"));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 11 21 31"), "bad.fap:5: ",
                      "expected 2 values after the frame number for 2 masked-in FAPs, found 3"));
}

TEST(FapBadInput, ValueCountCountsFap1AsFourFieldsAndFap2AsSix) {
  std::string text = withLine(validText(), 4, maskLine({1, 2, 3}));
  EXPECT_TRUE(parseFap(withLine(text, 5, "1 1 2 3 4 1 2 3 4 5 6 7"), "good.fap").masked(1, 2));
  EXPECT_TRUE(rejects(withLine(text, 5, "1 1 2 3 4 7"), "bad.fap:5: ",
                      "expected 11 values after the frame number for 3 masked-in FAPs (FAP 1 has "
                      "4 fields, FAP 2 has 6), found 5"));
}

TEST(FapBadInput, NonNumericValue) {
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 11 abc"), "bad.fap:5: ",
                      "expected a finite number for FAP 19 (close_t_l_eyelid), found \"abc\""));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 0x1F 21"), "bad.fap:5: ",
                      "expected a finite number for FAP 3 (open_jaw), found \"0x1F\""));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 1,5 21"), "bad.fap:5: ", "found \"1,5\""));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1 +-5 21"), "bad.fap:5: ", "found \"+-5\""));
  EXPECT_TRUE(
      rejects(withLine(validText(), 5, "1 \xc3\xa9 21"), "bad.fap:5: ", "found \"\\xc3\\xa9\""));
}

TEST(FapBadInput, NonNumericHighLevelField) {
  std::string text = withLine(validText(), 4, maskLine({1}));
  EXPECT_TRUE(rejects(withLine(text, 5, "1 3 x 40 0"), "bad.fap:5: ",
                      "expected a finite number for FAP 1 (viseme) field 2, found \"x\""));
}

TEST(FapBadInput, NanInfinityAndOverflowValues) {
  for (std::string v : {"nan", "NaN", "inf", "-inf", "infinity", "1e999", "1e39"}) {
    EXPECT_TRUE(
        rejects(withLine(validText(), 3, "0 10 " + v), "bad.fap:3: ",
                "expected a finite number for FAP 19 (close_t_l_eyelid), found \"" + v + "\""));
  }
}

// A value is refused only when it rounds to an infinite float: FLT_MAX as float writers print it
// (8 digits, slightly above FLT_MAX as a double) reads as FLT_MAX.
TEST(FapBadInput, ValuesRoundingToAFiniteFloatAreReadAndOthersRefused) {
  for (std::string v : {"3.4028235e38", "-3.4028235e38", "3.40282356e38"}) {
    const Clip clip = parseFap(withLine(validText(), 3, "0 " + v + " 20"), "good.fap");
    EXPECT_EQ(std::fabs(clip.value(0, 3)), std::numeric_limits<float>::max()) << v;
  }
  for (std::string v : {"3.4028236e38", "-3.4028236e38", "3.402823567797337e38"}) {
    EXPECT_TRUE(rejects(withLine(validText(), 3, "0 " + v + " 20"), "bad.fap:3: ",
                        "expected a finite number for FAP 3 (open_jaw), found \"" + v + "\""));
  }
}

TEST(FapBadInput, MaskEntryOtherThanZeroOrOne) {
  std::string mask = maskLine({3, 19});
  mask[8] = '2';  // FAP 5
  EXPECT_TRUE(rejects(withLine(validText(), 4, mask),
                      "bad.fap:4: ", "expected mask entry 0 or 1 for FAP 5, found \"2\""));
  mask[8] = 'x';
  EXPECT_TRUE(rejects(withLine(validText(), 4, mask), "bad.fap:4: ", "found \"x\""));
}

TEST(FapBadInput, MaskOfTheWrongLength) {
  std::string mask = maskLine({3, 19});
  EXPECT_TRUE(rejects(withLine(validText(), 4, mask.substr(2)), "bad.fap:4: ",
                      "expected a mask of 68 entries (or 69 ending in 0, as Greta writes), found "
                      "67 entries"));
  EXPECT_TRUE(rejects(withLine(validText(), 4, mask + " 0 0"), "bad.fap:4: ", "found 70 entries"));
  EXPECT_TRUE(rejects(withLine(validText(), 4, mask + " 1"),
                      "bad.fap:4: ", "expected the 69th mask entry to be 0, found \"1\""));
}

TEST(FapBadInput, FrameNumbersOutOfOrderRepeatedOrWithGaps) {
  const std::string expected =
      "expected frame number 1 (frames are numbered 0, 1, 2, ... in "
      "order), found ";
  EXPECT_TRUE(rejects(withLine(validText(), 5, "0 11 21"), "bad.fap:5: ", expected + "\"0\""));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "2 11 21"), "bad.fap:5: ", expected + "\"2\""));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "-1 11 21"), "bad.fap:5: ", expected + "\"-1\""));
  EXPECT_TRUE(rejects(withLine(validText(), 5, "1.0 11 21"), "bad.fap:5: ", expected + "\"1.0\""));
}

TEST(FapBadInput, FrameNumberAtOrBeyondTheHeaderCount) {
  EXPECT_TRUE(rejects(withLine(validText(), 5, "3 11 21"),
                      "bad.fap:5: ", "found \"3\", beyond the header's 3 frames"));
}

TEST(FapBadInput, MoreFramesThanTheHeaderSays) {
  std::string text = validText() + maskLine({3, 19}) + "\n3 13 23\n";
  EXPECT_TRUE(rejects(text, "bad.fap:8: ",
                      "expected end of file after the 3 frames the header declares, found more"));
}

TEST(FapBadInput, FewerFramesThanTheHeaderSays) {
  EXPECT_TRUE(rejects(withLine(validText(), 1, "2.1 test 25 4"), "bad.fap:1: ",
                      "expected 4 frames as the header declares, found 3 (file ends at line 7)"));
}

TEST(FapTolerated, CrlfCommentsBlankLinesTabsPlusSignsAndABom) {
  std::string text = "\xEF\xBB\xBF# exported\r\n\r\n" + withLine(validText(), 3, "0\t+10   20 ");
  text = withLine(text, 6, "# between mask and values\n\n" + maskLine({3, 19}));
  Clip clip = parseFap(text, "good.fap");
  EXPECT_EQ(clip.frames, 3);
  EXPECT_EQ(clip.value(0, 3), 10.0f);
  EXPECT_EQ(clip.value(1, 19), 21.0f);
  EXPECT_TRUE(clip.dialect.comments);
  EXPECT_TRUE(clip.dialect.trailingSpaces);
}

TEST(FapTolerated, ZeroFramesAndMaskWidthChangingBetweenFrames) {
  EXPECT_EQ(parseFap("2.1 empty 25 0\n", "good.fap").frames, 0);
  Clip clip = parseFap(withLine(validText(), 4, maskLine({3, 19}) + " 0"), "good.fap");
  EXPECT_EQ(clip.dialect.maskWidth, 69);
  EXPECT_EQ(clip.value(1, 3), 11.0f);
}

// A file on disk to read back; removed with its directory at the end of the test.
std::string writeTemp(const std::string& dir, const std::string& name, const std::string& text) {
  std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

::testing::AssertionResult readRejects(const std::string& path, const std::string& where,
                                       const std::string& phrase) {
  return throwsInputError([&] { readFap(path); }, where, phrase);
}

TEST(FapReadFile, ErrorsNameTheFileAsGiven) {
  std::string dir = test::tempDir();
  std::string path = writeTemp(dir, "bad.fap", withLine(validText(), 5, "1 11"));
  EXPECT_TRUE(readRejects(path, path + ":5: ", "found 1"));
  EXPECT_TRUE(readRejects(dir + "/missing.fap",
                          dir + "/missing.fap: ", "cannot open: No such file or directory"));
  EXPECT_TRUE(readRejects(dir, dir + ": ", "expected a regular file, found a directory"));
  fs::remove_all(dir);
}

TEST(FapReadFile, RefusesFilesOverTheSizeLimitWithoutReadingThem) {
  std::string dir = test::tempDir();
  std::string path = writeTemp(dir, "huge.fap", "");
  fs::resize_file(path, kMaxFapFileBytes + 1);  // sparse: costs no disk
  EXPECT_TRUE(readRejects(path, path + ": ",
                          "expected a FAP file of at most 1073741824 bytes, found 1073741825"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace facemote
