// AtomicBatch: files land together, complete, below their root and never through a link, and a
// failure leaves only what it says landed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core_cpu/atomic_batch.h"
#include "core_cpu/error.h"
#include "core_cpu/unnamed_file.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

// Every test runs with unnamed temporaries (where this file system has them) and named ones.
class AtomicBatchTest : public ::testing::TestWithParam<AtomicBatch::Temporaries> {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '-');  // "Test/1"
    dir_ = fs::temp_directory_path() / ("facemote-batch-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "sub");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The directory the batches write below.
  Directory root() const { return Directory::open(dir_.string()); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Every file under the directory, relative, sorted: temporaries included.
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir_).string());
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  static std::string contents(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
};

TEST_P(AtomicBatchTest, NothingIsInPlaceBeforeTheCommitAndEverythingAfter) {
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  batch.add("a.fap", "alpha");
  batch.add("sub/b.fap", "beta");
  EXPECT_EQ(batch.pending(), 2u);
  EXPECT_FALSE(fs::exists(path("a.fap")));  // only its temporary so far
  batch.commit();
  EXPECT_EQ(batch.landed(), 2u);
  EXPECT_EQ(batch.pending(), 0u);
  EXPECT_EQ(contents(path("a.fap")), "alpha");
  EXPECT_EQ(contents(path("sub/b.fap")), "beta");
  EXPECT_EQ(files(), (std::vector<std::string>{"a.fap", "sub/b.fap"}));  // no temporary left
}

// A temporary of 1 MiB or more starts its writeback as soon as it is written (not waiting), and
// one of 16 MiB or more goes to the disk with O_DIRECT, or in 8 MiB slices dropped from the page
// cache where that is refused or turned off: each still lands whole, only at the commit, and one
// never committed still leaves nothing.
TEST_P(AtomicBatchTest, ALargeTemporaryLandsWholeAtTheCommitOnly) {
  for (const char* directIo : {"1", "0"})
    for (const std::size_t bytes : {std::size_t{3} << 20, (std::size_t{16} << 20) + 4097}) {
      SCOPED_TRACE(std::to_string(bytes) + " bytes, FACEMOTE_DIRECT_IO=" + directIo);
      ::setenv("FACEMOTE_DIRECT_IO", directIo, 1);
      fs::remove_all(dir_);
      fs::create_directories(dir_);
      std::string large(bytes, 'x');
      for (std::size_t i = 0; i < large.size(); i += 4096)
        large[i] = static_cast<char>('a' + i % 26);
      const Directory top = root();
      {
        AtomicBatch dropped(top, GetParam());
        dropped.add("dropped.fap", large);
      }
      AtomicBatch batch(top, GetParam());
      batch.add("large.fap", large);
      EXPECT_FALSE(fs::exists(path("large.fap")));
      batch.commit();
      EXPECT_EQ(contents(path("large.fap")), large);
      EXPECT_EQ(files(), (std::vector<std::string>{"large.fap"}));
    }
  ::unsetenv("FACEMOTE_DIRECT_IO");
}

TEST_P(AtomicBatchTest, AnUncommittedBatchLeavesTheOldFilesAndNoTemporaries) {
  std::ofstream(path("a.fap")) << "old";
  {
    const Directory top = root();
    AtomicBatch batch(top, GetParam());
    batch.add("a.fap", "new");
    batch.add("c.fap", "gamma");
  }  // destroyed without a commit
  EXPECT_EQ(contents(path("a.fap")), "old");
  EXPECT_EQ(files(), (std::vector<std::string>{"a.fap"}));
}

TEST_P(AtomicBatchTest, AFailedRenameKeepsTheFilesBeforeItAndRemovesTheRest) {
  fs::create_directories(path("b.fap"));  // a directory where the second file should go
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  batch.add("a.fap", "alpha");
  batch.add("b.fap", "beta");
  batch.add("c.fap", "gamma");
  try {
    batch.commit();
    FAIL() << "renaming over a directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("b.fap: cannot rename temporary file over it"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(batch.landed(), 1u);
  EXPECT_EQ(contents(path("a.fap")), "alpha");
  EXPECT_EQ(files(), (std::vector<std::string>{"a.fap"}));  // c.fap's temporary is gone too
}

TEST_P(AtomicBatchTest, AFileThatCannotBeCreatedFailsAtOnceNamingIt) {
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  batch.add("a.fap", "alpha");
  EXPECT_THROW(batch.add("missing/x.fap", "x"), std::runtime_error);
  EXPECT_EQ(batch.pending(), 1u);  // the earlier file is still there to commit
  batch.commit();
  EXPECT_EQ(files(), (std::vector<std::string>{"a.fap"}));
}

TEST_P(AtomicBatchTest, RemoveLandedTakesBackWhatTheLastCommitPutInPlace) {
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  batch.add("a.fap", "alpha");
  batch.commit();
  batch.add("sub/b.fap", "beta");
  batch.add("c.fap", "gamma");
  batch.commit();
  batch.removeLanded();
  EXPECT_EQ(batch.landed(), 0u);
  EXPECT_EQ(files(), (std::vector<std::string>{"a.fap"}));  // the earlier commit's file stays
}

TEST_P(AtomicBatchTest, ALinkOnTheWayIsRefusedAndNothingLandsWhereItLeads) {
  const fs::path outside = dir_.string() + "-outside";
  fs::remove_all(outside);
  fs::create_directories(outside);
  fs::create_directory_symlink(outside, dir_ / "link");
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  try {
    batch.add("link/x.fap", "x");
    FAIL() << "wrote through a link";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("link: is a symbolic link"), std::string::npos)
        << e.what();
  }
  batch.commit();
  EXPECT_TRUE(fs::is_empty(outside));
  fs::remove_all(outside);
}

TEST_P(AtomicBatchTest, AnExistingLinkAtATargetNameIsReplacedNotWrittenThrough) {
  std::ofstream(path("elsewhere.txt")) << "keep";
  fs::create_symlink(dir_ / "elsewhere.txt", dir_ / "a.fap");
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  batch.add("a.fap", "alpha");
  batch.commit();
  EXPECT_FALSE(fs::is_symlink(dir_ / "a.fap"));
  EXPECT_EQ(contents(path("a.fap")), "alpha");
  EXPECT_EQ(contents(path("elsewhere.txt")), "keep");
}

TEST_P(AtomicBatchTest, TemporariesWrittenOnManyThreadsLandInTheOrderAdded) {
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  std::vector<std::optional<AtomicBatch::Temporary>> written(64);
  {
    std::vector<std::jthread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        for (std::size_t i = t; i < written.size(); i += 4) {
          written[i].emplace(
              batch.write((i % 2 ? "sub/" : "") + std::to_string(i), "#" + std::to_string(i)));
        }
      });
    }
  }
  for (auto& file : written) batch.add(std::move(*file));
  batch.commit();
  EXPECT_EQ(batch.landed(), written.size());
  for (std::size_t i = 0; i < written.size(); ++i)
    EXPECT_EQ(contents(path((i % 2 ? "sub/" : "") + std::to_string(i))), "#" + std::to_string(i));
  EXPECT_EQ(files().size(), written.size());  // no temporary left
}

TEST_P(AtomicBatchTest, ATemporaryNeverAddedIsRemoved) {
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  {
    AtomicBatch::Temporary dropped = batch.write("sub/a.fap", "alpha");
    const bool unnamed = GetParam() == AtomicBatch::Temporaries::kUnnamedWherePossible &&
                         UnnamedFile::open(top, "probe").valid();
    EXPECT_EQ(files().size(), unnamed ? 0u : 1u);  // a named temporary; an unnamed one has none
  }
  EXPECT_TRUE(files().empty());
  batch.commit();
  EXPECT_EQ(batch.landed(), 0u);
}

TEST_P(AtomicBatchTest, AnExistingFileAtATargetNameIsReplacedWhole) {
  std::ofstream(path("sub/a.fap")) << "an older, longer text";
  const Directory top = root();
  AtomicBatch batch(top, GetParam());
  batch.add("sub/a.fap", "alpha");
  batch.add("b.fap", "beta");
  batch.commit();
  EXPECT_EQ(batch.landed(), 2u);
  EXPECT_EQ(contents(path("sub/a.fap")), "alpha");
  EXPECT_EQ(files(), (std::vector<std::string>{"b.fap", "sub/a.fap"}));  // no temporary left
}

INSTANTIATE_TEST_SUITE_P(Temporaries, AtomicBatchTest,
                         ::testing::Values(AtomicBatch::Temporaries::kUnnamedWherePossible,
                                           AtomicBatch::Temporaries::kNamed),
                         [](const auto& info) {
                           return info.param == AtomicBatch::Temporaries::kNamed ? "Named"
                                                                                 : "Unnamed";
                         });

}  // namespace
}  // namespace facemote
