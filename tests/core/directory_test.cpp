// Directory opens below itself one name at a time without following links; IoError carries the
// errno, so a full disk can be told from other failures.
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "core_cpu/directory.h"
#include "core_cpu/error.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

TEST(DirectoryTest, SubCreatesEachComponentAndRefusesALinkNamingIt) {
  const std::string dir = test::tempDir();
  const Directory top = Directory::open(dir);
  const Directory nested = top.sub("a/b", true);
  EXPECT_EQ(nested.path(), dir + "/a/b");
  EXPECT_TRUE(fs::is_directory(fs::path(dir) / "a" / "b"));
  fs::create_directory_symlink(fs::path(dir) / "a", fs::path(dir) / "link");
  try {
    top.sub("link/b", false);
    FAIL() << "opened a directory through a link";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + "/link: is a symbolic link; refusing to write through it");
  }
  std::ofstream(fs::path(dir) / "file") << "x";
  EXPECT_THROW(top.sub("file", true), InputError);
  EXPECT_THROW(top.sub("..", false), InputError);
  EXPECT_THROW(Directory::open(dir + "/missing"), IoError);
  fs::remove_all(dir);
}

TEST(IoErrorTest, SaysWhenTheDiskIsFullAndKeepsBothOfTwoErrors) {
  const IoError full("out/x.fap", "cannot write temporary file", ENOSPC);
  EXPECT_EQ(std::string(full.what()),
            "out/x.fap: cannot write temporary file: " +
                std::error_code(ENOSPC, std::generic_category()).message());
  EXPECT_TRUE(isDiskFull(full));
  EXPECT_TRUE(isDiskFull(IoError("q", "cannot write", EDQUOT)));
  EXPECT_FALSE(isDiskFull(IoError("x", "cannot write", EIO)));
  EXPECT_FALSE(isDiskFull(std::runtime_error("device lost")));
  const IoError both = full.after(std::runtime_error("first"));
  EXPECT_EQ(both.err(), ENOSPC);
  EXPECT_EQ(std::string(both.what()).rfind("first; then out/x.fap: cannot write", 0), 0u);
}

}  // namespace
}  // namespace facemote
