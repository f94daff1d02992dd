// DirectStream: a file's slices through O_DIRECT, the partial blocks at a run's ends through the
// page cache. Whatever the path, the file ends up holding exactly the bytes given at their
// offsets, and no byte outside the slices is touched (a shard's neighbour shares those blocks).
#include "core_cpu/direct_stream.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "core_cpu/error.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kFileBytes = 3 * DirectStream::kBufferBytes + 12345;

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A file of `kFileBytes` of '.', open for reading and writing.
UniqueFd dottedFile(const fs::path& path) {
  std::ofstream(path, std::ios::binary) << std::string(kFileBytes, '.');
  return UniqueFd(::open(path.c_str(), O_RDWR | O_CLOEXEC));
}

// Whether this file system takes O_DIRECT at all (tmpfs before Linux 6.6 does not).
bool takesDirect(const fs::path& path) {
  const UniqueFd fd(::open(path.c_str(), O_WRONLY | O_DIRECT | O_CLOEXEC));
  return fd.get() >= 0;
}

struct Slice {
  std::uint64_t at;
  std::string bytes;
};

// Slices in file order, of sizes from 1 byte to past a buffer, at unaligned offsets, some
// contiguous, some after a gap; `expected` gets each one's bytes.
std::vector<Slice> slicesOf(std::string& expected) {
  std::mt19937_64 random(7);
  std::vector<Slice> slices;
  std::uint64_t at = 4097;
  while (true) {
    const std::uint64_t size =
        random() % 4 == 0 ? random() % (DirectStream::kBufferBytes + 9000) : 1 + random() % 30000;
    if (at + size > kFileBytes) break;
    std::string bytes(size, '\0');
    for (char& c : bytes) c = static_cast<char>('a' + random() % 26);
    expected.replace(at, size, bytes);
    slices.push_back({at, std::move(bytes)});
    at += size + (random() % 3 == 0 ? random() % 10000 : 0);
  }
  return slices;
}

void writeAndCheck(DirectStream::Mode mode, const char* name) {
  const fs::path path = fs::path(test::tempDir()) / name;
  const UniqueFd fd = dottedFile(path);
  std::string expected(kFileBytes, '.');
  const std::vector<Slice> slices = slicesOf(expected);
  ASSERT_GT(slices.size(), 20u);
  DirectStream stream(fd.get(), path.string(), mode);
  EXPECT_EQ(stream.direct(), mode == DirectStream::Mode::kDirect && takesDirect(path));
  for (const Slice& slice : slices) stream.write(slice.at, slice.bytes);
  stream.flush();
  EXPECT_TRUE(fileBytes(path) == expected) << "the file differs from the slices given";
}

TEST(DirectStream, DirectWritesExactlyTheSlices) {
  writeAndCheck(DirectStream::Mode::kDirect, "direct.bin");
}

TEST(DirectStream, BufferedWritesExactlyTheSlices) {
  writeAndCheck(DirectStream::Mode::kBuffered, "buffered.bin");
}

// Whether this file system refuses an O_DIRECT write of 1 byte at offset 1 (ext4 and xfs do).
bool refusesUnaligned(const fs::path& path) {
  const UniqueFd fd(::open(path.c_str(), O_WRONLY | O_DIRECT | O_CLOEXEC));
  return fd.get() >= 0 && ::pwrite(fd.get(), "x", 1, 1) < 0 && errno == EINVAL;
}

// With no alignment at all a direct write is refused where the file system wants one: the stream
// then writes everything through the page cache, and the file is still exactly the slices.
TEST(DirectStream, ARefusedDirectWriteFallsBackToOrdinaryWrites) {
  const fs::path path = fs::path(test::tempDir()) / "refused.bin";
  const UniqueFd fd = dottedFile(path);
  const bool refuses = refusesUnaligned(path);
  std::string expected(kFileBytes, '.');
  const std::vector<Slice> slices = slicesOf(expected);
  DirectStream stream(fd.get(), path.string(), DirectStream::Mode::kDirect, 1);
  for (const Slice& slice : slices) stream.write(slice.at, slice.bytes);
  stream.flush();
  EXPECT_EQ(stream.direct(), takesDirect(path) && !refuses);
  EXPECT_TRUE(fileBytes(path) == expected) << "the file differs from the slices given";
}

TEST(DirectStream, TheEnvironmentCanTurnItOff) {
  EXPECT_EQ(DirectStream::defaultMode(), DirectStream::Mode::kDirect);
  ::setenv("FACEMOTE_DIRECT_IO", "0", 1);
  EXPECT_EQ(DirectStream::defaultMode(), DirectStream::Mode::kBuffered);
  ::setenv("FACEMOTE_DIRECT_IO", "1", 1);
  EXPECT_EQ(DirectStream::defaultMode(), DirectStream::Mode::kDirect);
  ::unsetenv("FACEMOTE_DIRECT_IO");
}

TEST(DirectStream, SlicesOutOfOrderLandToo) {
  const fs::path path = fs::path(test::tempDir()) / "reversed.bin";
  const UniqueFd fd = dottedFile(path);
  std::string expected(kFileBytes, '.');
  DirectStream stream(fd.get(), path.string());
  for (std::uint64_t step = 1; step < 120; ++step) {  // backwards, 70,001 bytes apart
    const std::uint64_t at = 2 * DirectStream::kBufferBytes - step * 70001;
    const std::string bytes(5000, static_cast<char>('A' + step % 26));
    expected.replace(at, bytes.size(), bytes);
    stream.write(at, bytes);
  }
  stream.flush();
  EXPECT_TRUE(fileBytes(path) == expected);
}

TEST(DirectStream, AFlushPutsTheTakenBytesInTheFileAndTheStreamGoesOn) {
  const fs::path path = fs::path(test::tempDir()) / "flushed.bin";
  const UniqueFd fd = dottedFile(path);
  DirectStream stream(fd.get(), path.string());
  stream.write(10, "first");
  stream.flush();
  EXPECT_EQ(fileBytes(path).substr(8, 9), "..first..");
  stream.write(15, std::string(DirectStream::kAlign * 3, 'x'));  // on from the flushed run
  stream.flush();
  const std::string after = fileBytes(path);
  EXPECT_EQ(after.substr(8, 9), "..firstxx");
  EXPECT_EQ(after.substr(15 + DirectStream::kAlign * 3 - 2, 4), "xx..");
}

TEST(DirectStream, AReadOnlyDescriptorIsAnErrorNamingTheFile) {
  const fs::path path = fs::path(test::tempDir()) / "read-only.bin";
  dottedFile(path);
  const UniqueFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  DirectStream stream(fd.get(), path.string());
  EXPECT_FALSE(stream.direct());  // not reopened for writing behind the caller's back
  try {
    stream.write(0, "x");
    stream.flush();
    FAIL() << "a write to a read-only descriptor succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facemote
