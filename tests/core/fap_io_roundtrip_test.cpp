// Reading and writing FAP files loses nothing a user relies on: every shared file survives
// read -> write -> read, each dialect is recognised, and the atomic write leaves no debris.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

std::string sharedFile(const std::string& relative) {
  return (fs::path(test::sharedDataDir()) / relative).string();
}

std::string fileContents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string firstLine(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

// The written file holds integers rounded half away from zero, so values compare rounded.
// Masked-out values compare too: holding commutes with rounding.
void expectSameClip(const Clip& original, const Clip& reread) {
  ASSERT_EQ(reread.frames, original.frames);
  EXPECT_EQ(reread.fps, original.fps);  // exact: fps is written in its shortest round-trip form
  EXPECT_EQ(reread.mask, original.mask);
  int mismatches = 0;
  for (int f = 0; f < original.frames && mismatches < 5; ++f) {
    for (int fap = 3; fap <= kFapCount; ++fap) {
      if (reread.value(f, fap) != std::round(original.value(f, fap))) {
        ADD_FAILURE() << "frame " << f << " FAP " << fap << ": read " << original.value(f, fap)
                      << ", reread " << reread.value(f, fap);
        ++mismatches;
      }
    }
    for (int i = 0; i < kVisemeFields && original.masked(f, 1); ++i) {
      EXPECT_EQ(reread.viseme(f)[i], std::round(original.viseme(f)[i])) << "frame " << f;
    }
    for (int i = 0; i < kExpressionFields && original.masked(f, 2); ++i) {
      EXPECT_EQ(reread.expression(f)[i], std::round(original.expression(f)[i])) << "frame " << f;
    }
  }
}

TEST(FapRoundTrip, EverySharedFileSurvivesReadWriteReadAndRewritesByteIdentically) {
  std::vector<std::string> files = test::allSharedFiles();
  ASSERT_EQ(files.size(), 9u) << "six real clips and three dialects";
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    Clip original = readFap(path);
    std::string written = formatFap(original);
    Clip reread = parseFap(written, "written");
    expectSameClip(original, reread);
    EXPECT_EQ(formatFap(reread), written);
  }
}

TEST(FapRoundTrip, WrittenFilesUseThePortableDialect) {
  for (const std::string& path : test::allSharedFiles()) {
    SCOPED_TRACE(path);
    std::string written = formatFap(readFap(path));
    Dialect d = parseFap(written, "written").dialect;
    EXPECT_EQ(d.maskWidth, 68);
    EXPECT_FALSE(d.decimals);
    EXPECT_FALSE(d.comments);
    EXPECT_FALSE(d.crlf);
    EXPECT_FALSE(d.trailingSpaces);
    EXPECT_EQ(written.find('\r'), std::string::npos);
    EXPECT_EQ(written.find(" \n"), std::string::npos);
  }
}

TEST(FapRoundTrip, WriteFapThenReadFapGivesTheFormattedBytes) {
  std::string dir = test::tempDir();
  Clip original = readFap(sharedFile("xface/beg.fap"));
  std::string out = dir + "/beg-out.fap";
  writeFap(original, out);
  EXPECT_EQ(fileContents(out), formatFap(original));
  expectSameClip(original, readFap(out));
  fs::remove_all(dir);
}

TEST(FapDialect, XfaceClipsAreCrlfWithTrailingSpaces) {
  for (const std::string& path : test::realClips()) {
    SCOPED_TRACE(path);
    Clip clip = readFap(path);
    EXPECT_TRUE(clip.dialect.crlf);
    EXPECT_TRUE(clip.dialect.trailingSpaces);
    EXPECT_EQ(clip.dialect.maskWidth, 68);
    EXPECT_FALSE(clip.dialect.decimals);
    EXPECT_FALSE(clip.dialect.comments);
    EXPECT_EQ(clip.fps, 25.0);
    EXPECT_EQ(clip.version, "2.1");
  }
}

TEST(FapDialect, GretaHas69EntryMasksAndANameWithSpaces) {
  Clip clip = readFap(sharedFile("dialects/greta-69mask.fap"));
  EXPECT_EQ(clip.dialect.maskWidth, 69);
  EXPECT_FALSE(clip.dialect.crlf);
  EXPECT_EQ(clip.name, "AU Interpolation_7.fap");
  EXPECT_EQ(clip.frames, 60);
  EXPECT_EQ(firstLine(formatFap(clip)), "2.1 AU_Interpolation_7.fap 25 60");
}

TEST(FapDialect, DecimalValuesAreDetectedAndRoundedHalfAwayFromZeroOnWrite) {
  Clip clip = readFap(sharedFile("dialects/decimal-values-2997fps.fap"));
  EXPECT_TRUE(clip.dialect.decimals);
  EXPECT_FALSE(clip.dialect.trailingSpaces);
  EXPECT_EQ(clip.fps, 29.97);
  EXPECT_EQ(clip.frames, 90);
  EXPECT_EQ(clip.value(0, 3), 16.25f);  // exact: 16.25 is a float
  EXPECT_EQ(clip.value(0, 48), -467.75f);
  std::string written = formatFap(clip);
  EXPECT_EQ(firstLine(written), "2.1 Xface::FapFile 29.97 90");
  Clip reread = parseFap(written, "written");
  EXPECT_EQ(reread.value(0, 3), 16.0f);
  EXPECT_EQ(reread.value(0, 48), -468.0f);
  EXPECT_EQ(reread.value(0, 49), -1370.0f);
}

TEST(FapDialect, CommentsAndCrlfAndHighLevelFapFieldsAreRead) {
  Clip clip = readFap(sharedFile("dialects/high-level-and-comments.fap"));
  EXPECT_TRUE(clip.dialect.comments);
  EXPECT_TRUE(clip.dialect.crlf);
  EXPECT_EQ(clip.frames, 50);
  ASSERT_TRUE(clip.masked(10, 1));
  EXPECT_EQ(clip.viseme(10), (VisemeFields{3, 7, 40, 0}));
  ASSERT_TRUE(clip.masked(30, 2));
  EXPECT_EQ(clip.expression(30), (ExpressionFields{2, 40, 5, 10, 0, 0}));
  EXPECT_FALSE(clip.masked(0, 1));
  EXPECT_FALSE(clip.masked(0, 2));
}

TEST(FapContent, BegBlinkIsMaskedInOnSixFramesAndPeaksAt1024) {
  Clip clip = readFap(sharedFile("xface/beg.fap"));
  const int eyelid = *fapByName("close_t_l_eyelid");
  std::vector<int> maskedFrames;
  float peak = 0;
  for (int f = 0; f < clip.frames; ++f) {
    if (!clip.masked(f, eyelid)) continue;
    maskedFrames.push_back(f);
    peak = std::max(peak, clip.value(f, eyelid));
  }
  EXPECT_EQ(maskedFrames, (std::vector<int>{29, 30, 31, 32, 33, 34}));
  EXPECT_EQ(peak, 1024.0f);
  EXPECT_EQ(clip.value(28, eyelid), 0.0f);  // before the first masked-in value: 0
  EXPECT_EQ(clip.value(35, eyelid), 0.0f);  // after: the last masked-in value, 0
}

// Property over every file: a masked-out value repeats the previous frame's value (0 at first).
TEST(FapContent, MaskedOutValuesHoldTheLastMaskedInValue) {
  for (const std::string& path : test::allSharedFiles()) {
    SCOPED_TRACE(path);
    Clip clip = readFap(path);
    int checked = 0;
    for (int fap = 3; fap <= kFapCount; ++fap) {
      for (int f = 0; f < clip.frames; ++f) {
        if (clip.masked(f, fap)) continue;
        float expected = f == 0 ? 0.0f : clip.value(f - 1, fap);
        ASSERT_EQ(clip.value(f, fap), expected) << "frame " << f << " FAP " << fap;
        ++checked;
      }
    }
    EXPECT_GT(checked, 0);
  }
}

// A 68-entry mask line with only FAP 3 masked in, or nothing.
std::string maskWithFap3(bool in) {
  std::string mask = in ? "0 0 1" : "0 0 0";
  for (int fap = 4; fap <= kFapCount; ++fap) mask += " 0";
  return mask + "\n";
}

TEST(FapContent, HoldingUsesTheLastMaskedInValueNotZero) {
  Clip clip = parseFap("2.1 hold 25 3\n" + maskWithFap3(true) + "0 -7\n" + maskWithFap3(false) +
                           "1\n" + maskWithFap3(false) + "2\n",
                       "hold");
  EXPECT_EQ(clip.value(1, 3), -7.0f);
  EXPECT_EQ(clip.value(2, 3), -7.0f);
}

// A small clip built in code: FAP 1, 2 and 3 masked in on frame 0, nothing on frame 1.
Clip smallClip() {
  Clip clip;
  clip.resize(2);
  for (int fap = 1; fap <= 4; ++fap) clip.setMasked(0, fap, true);
  clip.setViseme(0, {2.5f, -2.5f, 0.5f, -0.4f});
  clip.setExpression(0, {1, 2, 3, 4, 5, 6});
  clip.value(0, 3) = 2.5f;
  clip.value(0, 4) = 0.0f;  // a masked-in zero must stay masked in
  return clip;
}

TEST(FapWrite, RoundsHalfAwayFromZeroAndNeverWritesMinusZero) {
  std::string written = formatFap(smallClip());
  std::string mask0 = "1 1 1 1";
  for (int i = 4; i < kFapCount; ++i) mask0 += " 0";
  EXPECT_EQ(written.substr(written.find('\n') + 1, mask0.size() + 1), mask0 + "\n");
  EXPECT_NE(written.find("\n0 3 -3 1 0 1 2 3 4 5 6 3 0\n"), std::string::npos) << written;
  EXPECT_EQ(written.find("-0"), std::string::npos);
}

TEST(FapWrite, KeepsEveryMaskBitIncludingMaskedInZeros) {
  Clip clip = smallClip();
  Clip reread = parseFap(formatFap(clip), "written");
  EXPECT_EQ(reread.mask, clip.mask);
  EXPECT_TRUE(reread.masked(0, 4));
  EXPECT_FALSE(reread.masked(1, 3));
}

TEST(FapWrite, HeaderNameIsOneTokenAndFpsReadsBackExactly) {
  Clip clip = smallClip();
  clip.name = "a b\tc";
  clip.fps = 1000.0 / 3.0;  // no short decimal form
  Clip reread = parseFap(formatFap(clip), "written");
  EXPECT_EQ(reread.name, "a_b_c");
  EXPECT_EQ(reread.fps, clip.fps);
  clip.name = "";
  EXPECT_EQ(parseFap(formatFap(clip), "written").name, "facemote");
}

// UTF-8, a Windows code page byte and whitespace other than spaces in the header: the version
// and every byte of the name but whitespace come back as read, and writing again changes nothing.
TEST(FapRoundTrip, OddBytesInNamesAndVersionsSurvive) {
  const std::string text =
      "\xC3\xA9t\xE9 caf\xC3\xA9\tn\x0bo\x0c\xFF\xFE 25 1\n" + maskWithFap3(true) + "0 5\n";
  const Clip clip = parseFap(text, "odd.fap");
  EXPECT_EQ(clip.version, "\xC3\xA9t\xE9");
  EXPECT_EQ(clip.name, "caf\xC3\xA9\tn\x0bo\x0c\xFF\xFE");
  const std::string written = formatFap(clip);
  const Clip reread = parseFap(written, "written");
  EXPECT_EQ(reread.version, clip.version);
  EXPECT_EQ(reread.name, "caf\xC3\xA9_n_o_\xFF\xFE");
  EXPECT_EQ(formatFap(reread), written);
}

// A clip made in memory may hold what the reader refuses (a byte-order mark, a version starting
// with '#', which would make the header a comment): the writer still writes a readable file.
TEST(FapWrite, NamesAndVersionsTheReaderWouldRefuseAreWrittenReadably) {
  Clip clip = smallClip();
  clip.version = "#2";
  clip.name =
      "a\xEF\xBB\xBF"
      "b\xEF\xBB";
  const Clip reread = parseFap(formatFap(clip), "written");
  EXPECT_EQ(reread.version, "_2");
  EXPECT_EQ(reread.name, "a_b\xEF\xBB");
  clip.name = std::string(kMaxFapNameBytes + 1, 'n');
  EXPECT_THROW(formatFap(clip), std::invalid_argument);
}

TEST(FapWrite, RefusesAClipItCannotWriteFaithfully) {
  Clip clip = smallClip();
  clip.value(0, 3) = std::nanf("");
  EXPECT_THROW(formatFap(clip), std::invalid_argument);
  for (double fps : {0.0, 0.5, 1001.0}) {  // rates the reader refuses
    clip = smallClip();
    clip.fps = fps;
    EXPECT_THROW(formatFap(clip), std::invalid_argument) << fps;
  }
  clip = smallClip();
  clip.values.pop_back();
  EXPECT_THROW(formatFap(clip), std::invalid_argument);
}

std::vector<std::string> entriesOf(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(FapAtomicWrite, SuccessLeavesOnlyTheTargetAndReplacesIt) {
  std::string dir = test::tempDir();
  writeFileAtomic(dir + "/out.fap", "first\n");
  writeFileAtomic(dir + "/out.fap", "second\n");
  EXPECT_EQ(fileContents(dir + "/out.fap"), "second\n");
  EXPECT_EQ(entriesOf(dir), std::vector<std::string>{"out.fap"});
  fs::remove_all(dir);
}

TEST(FapAtomicWrite, MissingDirectoryThrowsNamingThePathAndLeavesNothing) {
  std::string dir = test::tempDir();
  std::string target = dir + "/no-such-dir/out.fap";
  try {
    writeFileAtomic(target, "x\n");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    std::string msg = e.what();
    EXPECT_EQ(msg.rfind(target + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  }
  EXPECT_TRUE(entriesOf(dir).empty());
  fs::remove_all(dir);
}

TEST(FapAtomicWrite, RenameFailureRemovesTheTemporary) {
  std::string dir = test::tempDir();
  fs::create_directory(dir + "/occupied");
  fs::create_directory(dir + "/occupied/child");  // a non-empty directory cannot be renamed over
  EXPECT_THROW(writeFileAtomic(dir + "/occupied", "x\n"), std::runtime_error);
  EXPECT_EQ(entriesOf(dir), std::vector<std::string>{"occupied"});
  fs::remove_all(dir);
}

}  // namespace
}  // namespace facemote
