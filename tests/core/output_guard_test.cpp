// Where outputs may go: never onto an input under any name, never onto anything but a regular
// file, never through a link; `-` is standard output. writeFileAtomic keeps the same rules.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

class OutputGuardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::tempDir();
    input_ = path("in.fap");
    std::ofstream(input_) << "input";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  static std::string contents(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // checkOutputFile's message for `output`, or "" when it accepts it.
  std::string refusal(const std::string& output) const {
    try {
      checkOutputFile(output, std::vector<std::string>{input_});
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  }

  std::string dir_;
  std::string input_;
};

TEST_F(OutputGuardTest, AcceptsANewFileOrARegularFileThatIsNoInput) {
  EXPECT_EQ(refusal(path("new.fap")), "");
  std::ofstream(path("old.fap")) << "old";
  EXPECT_EQ(refusal(path("old.fap")), "");
  EXPECT_EQ(refusal("-"), "");  // standard output here is not the input
}

TEST_F(OutputGuardTest, RefusesTheInputUnderAnyName) {
  const std::string expected = "is the input " + input_ + "; refusing to overwrite it";
  EXPECT_EQ(refusal(input_), input_ + ": " + expected);
  EXPECT_EQ(refusal(dir_ + "/./in.fap"), dir_ + "/./in.fap: " + expected);
  fs::create_symlink(input_, path("soft.fap"));
  EXPECT_EQ(refusal(path("soft.fap")), path("soft.fap") + ": " + expected);
  fs::create_hard_link(input_, path("hard.fap"));
  EXPECT_EQ(refusal(path("hard.fap")), path("hard.fap") + ": " + expected);
}

TEST_F(OutputGuardTest, RefusesStandardOutputWhenItIsAnInput) {
  const int saved = ::dup(STDOUT_FILENO);
  const int in = ::open(input_.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(in, 0);
  ::dup2(in, STDOUT_FILENO);
  const std::string message = refusal("-");
  ::dup2(saved, STDOUT_FILENO);
  ::close(in);
  ::close(saved);
  EXPECT_EQ(message, "standard output is the input " + input_ + "; refusing to overwrite it");
}

TEST_F(OutputGuardTest, RefusesLinksDirectoriesFifosDevicesAndEmptyOrDanglingNames) {
  fs::create_symlink(path("nowhere"), path("dangling.fap"));
  EXPECT_NE(refusal(path("dangling.fap")).find("is a symbolic link"), std::string::npos);
  EXPECT_EQ(refusal(dir_), dir_ + ": is a directory; expected a file name");
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  EXPECT_EQ(refusal(path("fifo")),
            path("fifo") + ": is a FIFO, not a regular file; refusing to replace it");
  EXPECT_EQ(refusal("/dev/null"),
            "/dev/null: is a device, not a regular file; refusing to replace it");
  EXPECT_EQ(refusal(""), "the output is an empty path; expected a file name");
  EXPECT_EQ(refusal(path("missing/x.fap")),
            path("missing/x.fap") + ": its directory " + path("missing") + " does not exist");
  EXPECT_NE(refusal(path("in.fap/x")).find("cannot be an output"), std::string::npos);
}

TEST_F(OutputGuardTest, WriteFileAtomicReplacesOnlyRegularFiles) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  EXPECT_THROW(writeFileAtomic(path("fifo"), "x"), InputError);
  fs::create_symlink(input_, path("link.fap"));
  EXPECT_THROW(writeFileAtomic(path("link.fap"), "x"), InputError);
  EXPECT_THROW(writeFileAtomic(dir_, "x"), InputError);
  EXPECT_THROW(writeFileAtomic(dir_ + "/", "x"), InputError);
  EXPECT_TRUE(fs::is_fifo(path("fifo")));
  EXPECT_TRUE(fs::is_symlink(path("link.fap")));
  EXPECT_EQ(contents(input_), "input");
  writeFileAtomic(path("plain.fap"), "one");
  writeFileAtomic(path("plain.fap"), "two");
  EXPECT_EQ(contents(path("plain.fap")), "two");
}

TEST_F(OutputGuardTest, AnOutputDirectoryHoldsNoInputAndNoLinkWhereItsDirectoriesGo) {
  const std::vector<std::string> inputs{input_};
  EXPECT_NO_THROW(checkOutputDirectory(path("new"), inputs, std::vector<std::string>{"a"}));
  EXPECT_THROW(checkOutputDirectory(dir_, inputs, {}), InputError);  // the input is in it
  fs::create_directories(path("out/real"));
  fs::create_directory_symlink(dir_, path("out/link"));
  EXPECT_NO_THROW(checkOutputDirectory(path("out"), inputs, std::vector<std::string>{"real"}));
  try {
    checkOutputDirectory(path("out"), inputs, std::vector<std::string>{"real", "link"});
    FAIL() << "accepted a link where a clip directory goes";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path("out/link") + ": is a symbolic link; refusing to write through it");
  }
  std::ofstream(path("file")) << "x";
  EXPECT_THROW(checkOutputDirectory(path("file"), inputs, {}), InputError);
}

}  // namespace
}  // namespace facemote
