// SharedNpyFile: the array shards and resumed runs share in a dataset's staging directory. The
// first to need it creates it whole (filled before its name appears); every later one opens that
// array, never through a link, and only when its header is the layout's.
#include "core_cpu/npy_shared.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "core_cpu/content_hash.h"
#include "core_cpu/error.h"
#include "tests/core/error_support.h"
#include "tests/core/npy_test_support.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

using test::namesIn;

TEST(SharedNpyFile, TheFirstCreatesAndFillsTheOthersOpen) {
  const fs::path dir = test::tempDir();
  const Directory root = Directory::open(dir.string());
  int fills = 0;
  const auto fill = [&](SharedNpyFile& file) {
    ++fills;
    file.write<std::int32_t>(0, std::vector<std::int32_t>{7, 8, 9});
  };
  SharedNpyFile first = SharedNpyFile::openOrCreate(root, "a.npy", NpyDtype::kInt32, {3}, fill);
  SharedNpyFile second = SharedNpyFile::openOrCreate(root, "a.npy", NpyDtype::kInt32, {3}, fill);
  EXPECT_EQ(fills, 1);
  second.write<std::int32_t>(2, std::vector<std::int32_t>{10});  // seen through the first
  std::int32_t values[3] = {};
  first.readBytes(0, 3, reinterpret_cast<char*>(values));
  EXPECT_EQ(std::vector<std::int32_t>(values, values + 3), (std::vector<std::int32_t>{7, 8, 10}));
  const std::int32_t bytes[2] = {8, 10};
  EXPECT_EQ(first.hashOf(1, 2), contentHash({reinterpret_cast<const char*>(bytes), sizeof bytes}));
  EXPECT_EQ(namesIn(dir), std::vector<std::string>{"a.npy"});  // no temporary left
  EXPECT_EQ(readNpyHeader((dir / "a.npy").string()).shape, std::vector<std::uint64_t>{3});
}

TEST(SharedNpyFile, CreatorsRacingMakeOneArray) {
  const fs::path dir = test::tempDir();
  const Directory root = Directory::open(dir.string());
  std::atomic<int> fills{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      SharedNpyFile::openOrCreate(root, "b.npy", NpyDtype::kFloat32, {1000, 51},
                                  [&](SharedNpyFile& file) {
                                    ++fills;
                                    file.write<float>(0, std::vector<float>(51000, 1.5f));
                                  });
    });
  }
  for (std::thread& thread : threads) thread.join();
  // Each creator that lost its link removed its temporary; the array is one creator's, whole.
  EXPECT_EQ(namesIn(dir), std::vector<std::string>{"b.npy"});
  EXPECT_GE(fills.load(), 1);
  const SharedNpyFile b = SharedNpyFile::openExisting(root, "b.npy");
  std::vector<float> values(51000);
  b.readBytes(0, values.size(), reinterpret_cast<char*>(values.data()));
  EXPECT_EQ(values, std::vector<float>(51000, 1.5f));
}

TEST(SharedNpyFile, RefusesAnotherArrayOrALink) {
  const fs::path dir = test::tempDir();
  const Directory root = Directory::open(dir.string());
  const auto none = [](SharedNpyFile&) {};
  SharedNpyFile::openOrCreate(root, "c.npy", NpyDtype::kInt32, {4}, none);
  std::string error = test::inputErrorOf(
      [&] { SharedNpyFile::openOrCreate(root, "c.npy", NpyDtype::kInt32, {5}, none); });
  EXPECT_NE(error.find("c.npy: holds another array than this run lays out"), std::string::npos)
      << error;
  fs::create_symlink(dir / "c.npy", dir / "d.npy");
  error = test::inputErrorOf(
      [&] { SharedNpyFile::openOrCreate(root, "d.npy", NpyDtype::kInt32, {4}, none); });
  EXPECT_NE(error.find("d.npy: is a symbolic link"), std::string::npos) << error;
  fs::resize_file(dir / "c.npy", 10);  // cut
  error = test::inputErrorOf([&] { SharedNpyFile::openExisting(root, "c.npy"); });
  EXPECT_NE(error.find("c.npy"), std::string::npos) << error;
}

}  // namespace
}  // namespace facemote
