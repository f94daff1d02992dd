// Directory opens below itself one name at a time without following links.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../test_data.h"  // tests/ is not on the include path
#include "directory.h"
#include "error.h"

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

}  // namespace
}  // namespace facemote
