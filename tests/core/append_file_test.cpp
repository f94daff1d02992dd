// AppendFile: each append lands whole or not at all, a reservation is released, and it never
// creates over an existing name or through a link.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core_cpu/append_file.h"
#include "core_cpu/directory.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Lowers the file size limit for the test's duration, so a write past it fails (EFBIG) as a
// full disk would, without one; SIGXFSZ is ignored so the write returns the error instead.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lowered = saved_;
    lowered.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &lowered);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit saved_{};
  void (*previous_)(int);
};

TEST(AppendFileTest, AppendsLandInOrder) {
  const std::string dir = test::tempDir();
  {
    AppendFile file = AppendFile::create(Directory::open(dir), "log");
    file.append("one\n");
    file.append("two\n");
    EXPECT_EQ(file.size(), 8u);
  }
  EXPECT_EQ(contents(fs::path(dir) / "log"), "one\ntwo\n");
  fs::remove_all(dir);
}

TEST(AppendFileTest, AFailedAppendLeavesTheFileAsItWasBefore) {
  const std::string dir = test::tempDir();
  const fs::path path = fs::path(dir) / "log";
  {
    AppendFile file = AppendFile::create(Directory::open(dir), "log");
    const FileSizeLimit limit(100);
    file.append(std::string(60, 'a'));
    try {
      file.append(std::string(60, 'b'));  // the kernel writes 40 bytes of it, then refuses
      FAIL() << "an append past the file size limit succeeded";
    } catch (const IoError& e) {
      EXPECT_EQ(e.err(), EFBIG);
      EXPECT_NE(std::string(e.what()).find("log: cannot append 60 bytes"), std::string::npos)
          << e.what();
    }
    EXPECT_EQ(file.size(), 60u);
    EXPECT_EQ(contents(path), std::string(60, 'a'));  // no part of the failed append
    file.append(std::string(30, 'c'));                // and the next one follows on directly
  }
  EXPECT_EQ(contents(path), std::string(60, 'a') + std::string(30, 'c'));
  fs::remove_all(dir);
}

TEST(AppendFileTest, WhatWasReservedAndNotWrittenIsReleased) {
  const std::string dir = test::tempDir();
  const fs::path path = fs::path(dir) / "log";
  {
    AppendFile file = AppendFile::create(Directory::open(dir), "log");
    file.reserve(8 << 20);
    file.append("abc");
  }
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_size, 3);
  EXPECT_LT(st.st_blocks * 512, 1 << 20) << "the 8 MiB reservation was kept";
  fs::remove_all(dir);
}

TEST(AppendFileTest, NeverCreatesOverAnExistingNameOrALink) {
  const std::string dir = test::tempDir();
  std::ofstream(fs::path(dir) / "taken") << "old";
  fs::create_symlink(fs::path(dir) / "target", fs::path(dir) / "link");
  const Directory top = Directory::open(dir);
  EXPECT_THROW(AppendFile::create(top, "taken"), IoError);
  EXPECT_THROW(AppendFile::create(top, "link"), IoError);
  EXPECT_EQ(contents(fs::path(dir) / "taken"), "old");
  EXPECT_FALSE(fs::exists(fs::path(dir) / "target"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace facemote
