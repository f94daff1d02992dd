// What the pipeline cache and the lazy pipelines promise (docs/vulkan.md, "Pipeline cache"): a
// run creates only the pipelines its passes need, the cache file appears after the first backend
// and is read, not rewritten, by the next; a corrupt, truncated, foreign, oversized or linked file
// is ignored with the outputs bitwise the same; the file is never written through a link. The
// cache lives in a temporary directory: no test touches the user's cache.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "host/vk/pipeline_cache.h"
#include "host/vulkan_backend.h"
#include "tests/test_data.h"
#include "tests/vulkan/vk_test_env.h"

namespace facemote::vk::test {
namespace {

namespace fs = std::filesystem;

std::vector<char> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

class PipelineCacheTest : public VkTest {
 protected:
  void SetUp() override {
    VkTest::SetUp();
    dir_ = facemote::test::tempDir();
    clips_ = {readFap(facemote::test::realClips()[0])};
  }
  void TearDown() override {
    fs::remove_all(dir_);
    VkTest::TearDown();
  }

  // The outputs of `jobs` on the first real clip from a fresh backend with its cache in dir_;
  // the cache's notes go to notes_ (cleared first), the pipelines it created to created_.
  std::vector<std::vector<float>> run(const std::vector<Job>& jobs) {
    notes_.clear();
    VulkanOptions options;
    options.pipelineCacheDirectory = dir_;
    options.notice = [this](const std::string& line) { notes_.push_back(line); };
    std::vector<std::vector<float>> outputs(jobs.size());
    {
      VulkanBackend backend(context(), options);
      backend.run(clips_, jobs, Model{defaultTables(), std::nullopt},
                  [&](std::size_t j, const Clip& out) { outputs[j] = out.values; });
      created_ = backend.pipelinesCreated();
    }  // the cache is written as the backend goes
    return outputs;
  }
  std::vector<std::vector<float>> runQuick() { return run({{0, Effort{0, 0, 1, 0}}}); }

  bool noted(const std::string& text) const {
    for (const std::string& line : notes_) {
      if (line.find(text) != std::string::npos) return true;
    }
    return false;
  }
  std::string notes() const {
    std::string all;
    for (const std::string& line : notes_) all += "\n  " + line;
    return all;
  }
  // The one cache file in dir_ (fails the test unless there is exactly one).
  fs::path cacheFile() const {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir_)) files.push_back(entry.path());
    EXPECT_EQ(files.size(), 1u) << "files in the cache directory";
    return files.empty() ? fs::path() : files[0];
  }

  fs::path dir_;
  std::vector<Clip> clips_;
  std::vector<std::string> notes_;
  std::uint32_t created_ = 0;
};

TEST_F(PipelineCacheTest, ARunCreatesOnlyThePipelinesItsPassesNeed) {
  // Quick at 25 fps: the fused pass alone. Sustained adds sustain.comp. No model ranges: no clamp.
  runQuick();
  EXPECT_EQ(created_, 1u) << notes();
  EXPECT_TRUE(noted("created the fused pipeline")) << notes();
  run({{0, Effort{0, 0, 1, 0}}, {0, Effort{0, 0, -1, 0}}});
  EXPECT_EQ(created_, 2u) << notes();
  EXPECT_TRUE(noted("created the sustain pipeline")) << notes();
  EXPECT_FALSE(noted("created the modulate pipeline")) << notes();
}

TEST_F(PipelineCacheTest, TheFileAppearsAfterTheFirstBackendAndIsReadNotRewrittenByTheNext) {
  const auto first = runQuick();
  EXPECT_TRUE(noted("none yet at")) << notes();
  const fs::path file = cacheFile();
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(file.filename().string().rfind("pipelines-", 0), 0u) << file;
  EXPECT_TRUE(noted("wrote " + file.string())) << notes();
  const std::vector<char> written = readBytes(file);
  const auto written_time = fs::last_write_time(file);

  const auto second = runQuick();
  EXPECT_TRUE(noted("cache: read " + file.string())) << notes();
  EXPECT_FALSE(noted("wrote")) << "the same pipelines rewrote the cache:" << notes();
  EXPECT_EQ(readBytes(file), written);
  EXPECT_EQ(fs::last_write_time(file), written_time);
  EXPECT_EQ(second, first);  // float vectors compared bit for bit: the same pipelines
}

// Each way a cache file can be bad, made from a good one: ignored, outputs bitwise the same, and a
// good file written in its place.
TEST_F(PipelineCacheTest, ACorruptTruncatedForeignOrOversizedFileIsIgnored) {
  const auto reference = runQuick();
  const fs::path file = cacheFile();
  ASSERT_FALSE(file.empty());
  const std::vector<char> good = readBytes(file);
  ASSERT_GE(good.size(), 32u + sizeof(VkPipelineCacheHeaderVersionOne));
  // The driver's header of another vendor, with our own header's check made to match, so only
  // the check of VkPipelineCacheHeaderVersionOne can catch it.
  std::vector<char> foreignDevice = good;
  foreignDevice[32 + 8] ^= 0x5a;  // vendorID
  const auto data = std::as_bytes(std::span(foreignDevice).subspan(32));
  const std::uint64_t hash = hashBytes(data);
  std::memcpy(foreignDevice.data() + 24, &hash, sizeof(hash));
  std::vector<char> flipped = good;
  flipped.back() ^= 0x01;
  std::vector<char> otherKey = good;
  otherKey[8] ^= 0x01;
  const std::vector<std::pair<std::string, std::vector<char>>> bad{
      {"empty", {}},
      {"truncated to 10 bytes", {good.begin(), good.begin() + 10}},
      {"truncated data", {good.begin(), good.end() - 1}},
      {"a flipped bit", flipped},
      {"another key", otherKey},
      {"another device's driver header", foreignDevice},
      {"text", std::vector<char>(4096, 'x')}};
  for (const auto& [what, bytes] : bad) {
    SCOPED_TRACE(what);
    writeBytes(file, bytes);
    EXPECT_EQ(runQuick(), reference);
    EXPECT_TRUE(noted("ignored " + file.string())) << notes();
    EXPECT_EQ(readBytes(file), good) << "a good cache was not written in its place";
  }
  // Larger than a cache may be: refused from its size, unread (a sparse file: no disk used).
  fs::resize_file(file, kMaxPipelineCacheBytes + 4096);
  EXPECT_EQ(runQuick(), reference);
  EXPECT_TRUE(noted("more than a cache may be")) << notes();
}

TEST_F(PipelineCacheTest, TheFileIsNeverReadOrWrittenThroughASymbolicLink) {
  runQuick();
  const fs::path file = cacheFile();
  ASSERT_FALSE(file.empty());
  const std::vector<char> good = readBytes(file);
  const std::string outside = facemote::test::tempDir();
  const fs::path target = fs::path(outside) / "precious";
  writeBytes(target, {'k', 'e', 'e', 'p'});
  fs::remove(file);
  fs::create_symlink(target, file);
  runQuick();
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(file))) << "the link was replaced";
  EXPECT_EQ(readBytes(target), (std::vector<char>{'k', 'e', 'e', 'p'}));
  EXPECT_TRUE(noted("is a symbolic link")) << notes();
  // A link to a good cache is not followed either.
  writeBytes(target, good);
  runQuick();
  EXPECT_FALSE(noted("cache: read " + file.string())) << notes();
  EXPECT_TRUE(noted("cannot read " + file.string())) << notes();
  fs::remove_all(outside);
}

}  // namespace
}  // namespace facemote::vk::test
