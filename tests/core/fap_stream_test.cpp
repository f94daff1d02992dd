// readFap reads the file line by line through a bounded buffer: every file reads exactly as its
// text parses in memory (lines straddling the buffer included), a line at the bound is read and
// one byte more is refused, and an endless line is refused having read little of it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Both readings give the same clip, bit for bit, dialect included.
void expectIdentical(const Clip& read, const Clip& parsed) {
  EXPECT_EQ(read.version, parsed.version);
  EXPECT_EQ(read.name, parsed.name);
  EXPECT_EQ(read.fps, parsed.fps);
  ASSERT_EQ(read.frames, parsed.frames);
  EXPECT_TRUE(read.values == parsed.values) << "values differ";
  EXPECT_TRUE(read.mask == parsed.mask) << "masks differ";
  EXPECT_TRUE(read.visemes == parsed.visemes) << "FAP 1 fields differ";
  EXPECT_TRUE(read.expressions == parsed.expressions) << "FAP 2 fields differ";
  EXPECT_EQ(read.dialect.maskWidth, parsed.dialect.maskWidth);
  EXPECT_EQ(read.dialect.decimals, parsed.dialect.decimals);
  EXPECT_EQ(read.dialect.comments, parsed.dialect.comments);
  EXPECT_EQ(read.dialect.crlf, parsed.dialect.crlf);
  EXPECT_EQ(read.dialect.trailingSpaces, parsed.dialect.trailingSpaces);
}

// A 68-entry mask line with FAP 3 and 19 masked in.
std::string maskLine() {
  std::string mask;
  for (int fap = 1; fap <= kFapCount; ++fap) {
    mask += std::string(fap > 1 ? " " : "") + (fap == 3 || fap == 19 ? "1" : "0");
  }
  return mask;
}

// "F V W" padded with spaces and tabs to `length` bytes.
std::string valueLine(int frame, std::size_t length) {
  std::string line =
      std::to_string(frame) + " " + std::to_string(frame % 97) + " -" + std::to_string(frame % 13);
  while (line.size() < length) line += line.size() % 5 == 0 ? '\t' : ' ';
  return line;
}

TEST(FapStream, EverySharedFileReadsAsItsTextParses) {
  for (const std::string& path : test::allSharedFiles()) {
    SCOPED_TRACE(path);
    expectIdentical(readFap(path), parseFap(fileText(path), path));
  }
}

// Lines of every length up to the bound, CRLF and LF, comments and blank lines, over several
// times the reader's buffer: where a refill splits a line, a CRLF or a BOM-free start, nothing
// differs from parsing the whole text.
TEST(FapStream, LinesAroundTheBufferBoundariesReadAsInMemory) {
  const int frames = 40;
  std::string body;
  for (int f = 0; f < frames; ++f) {
    const char* end = f % 3 == 0 ? "\r\n" : "\n";
    if (f % 7 == 0)
      body += "# comment " + std::string(static_cast<std::size_t>(f) * 911, '#') + end;
    if (f % 5 == 0) body += std::string(static_cast<std::size_t>(f) * 37, ' ') + end;
    const std::size_t length = f % 4 == 0 ? kMaxFapLineBytes : 1 + (f * 40503u) % kMaxFapLineBytes;
    body += maskLine() + end + valueLine(f, length) + end;
  }
  const std::string text = "2.1 boundaries 25 " + std::to_string(frames) + "\n" + body;
  ASSERT_GT(text.size(), 8 * (kMaxFapLineBytes + 64 * 1024)) << "several buffers' worth";
  const std::string dir = test::tempDir();
  const Clip read = readFap(writeFile(dir + "/b.fap", text));
  expectIdentical(read, parseFap(text, "b.fap"));
  EXPECT_EQ(read.value(39, 3), 39 % 97);
  EXPECT_EQ(read.value(39, 19), -(39 % 13));
  EXPECT_TRUE(read.dialect.crlf);
  fs::remove_all(dir);
}

TEST(FapStream, ALineOfExactlyTheBoundIsReadAndOneByteMoreIsRefused) {
  const std::string head = "2.1 bound 25 1\n" + maskLine() + "\n";
  const std::string dir = test::tempDir();
  const std::string atBound = head + valueLine(0, kMaxFapLineBytes) + "\n";
  EXPECT_EQ(parseFap(atBound, "ok.fap").frames, 1);
  EXPECT_EQ(readFap(writeFile(dir + "/ok.fap", atBound)).frames, 1);
  const std::string over = head + valueLine(0, kMaxFapLineBytes + 1) + "\n";
  const std::string path = writeFile(dir + "/over.fap", over);
  for (bool fromFile : {false, true}) {
    try {
      fromFile ? readFap(path) : parseFap(over, path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_STREQ(
          e.what(),
          (path + ":3: expected a line of at most 65536 bytes, found a longer one").c_str());
    }
  }
  fs::remove_all(dir);
}

// Bytes this process has read with read() so far (/proc/self/io, "rchar").
long long bytesReadSoFar() {
  std::ifstream io("/proc/self/io");
  std::string key;
  long long value = -1;
  while (io >> key >> value) {
    if (key == "rchar:") return value;
  }
  ADD_FAILURE() << "/proc/self/io has no rchar";
  return -1;
}

// The case, at the size limit: one line of a gigabyte after the header (a sparse file:
// no disk). Refused at line 2 having read two buffers' worth, not the line.
TEST(FapStream, AnEndlessLineIsRefusedAtItsNumberHavingReadLittleOfIt) {
  const std::string dir = test::tempDir();
  const std::string path = writeFile(dir + "/endless.fap", "2.1 endless 25 1\n");
  fs::resize_file(path, kMaxFapFileBytes);
  const long long before = bytesReadSoFar();
  try {
    readFap(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 (path + ":2: expected a line of at most 65536 bytes, found a longer one").c_str());
  }
  EXPECT_LT(bytesReadSoFar() - before, 1 << 20);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace facemote
