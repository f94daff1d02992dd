// publishStaging lands a staged dataset whatever an earlier, killed publish left.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core_cpu/directory.h"
#include "core_cpu/npy_staging.h"
#include "tests/core/dataset_test_support.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

// A publish killed after it had put the array in place, before dataset.json: the next one gets
// the same file under both names, where rename(2) does nothing; no temporary may stay behind.
TEST(NpyStaging, APublishAfterAKilledOneLeavesNoTemporary) {
  const fs::path root = test::tempDir();
  const fs::path staging = root / std::string(kStagingDir);
  fs::create_directory(staging);
  test::writeText(staging / "a.npy", "staged rows");
  test::writeText(staging / std::string(kDatasetFile), R"({"arrays": {"a.npy": {}}})");
  fs::create_hard_link(staging / "a.npy", root / "a.npy");  // what the killed publish did
  publishStaging(Directory::open(root.string()));
  EXPECT_EQ(test::readText(root / "a.npy"), "staged rows");
  EXPECT_TRUE(fs::exists(root / std::string(kDatasetFile)));
  EXPECT_FALSE(fs::exists(root / ".a.npy.tmp-publish"));
  EXPECT_FALSE(fs::exists(staging));
}

}  // namespace
}  // namespace facemote
