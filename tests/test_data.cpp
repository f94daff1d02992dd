#include "tests/test_data.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

namespace facemote::test {
namespace fs = std::filesystem;

std::string sharedDataDir() {
  if (!fs::is_directory(FACEMOTE_SHARED_DATA)) {
    throw std::runtime_error("shared FAP data not found at " FACEMOTE_SHARED_DATA);
  }
  return FACEMOTE_SHARED_DATA;
}

static std::vector<std::string> fapFilesUnder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".fap") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> realClips() {
  auto files = fapFilesUnder(fs::path(sharedDataDir()) / "xface");
  if (files.size() != 6) throw std::runtime_error("expected 6 real clips under xface/");
  return files;
}

std::vector<std::string> allSharedFiles() {
  return fapFilesUnder(sharedDataDir());
}

std::string tempDir() {
  static std::atomic<int> counter{0};
  fs::path dir = fs::temp_directory_path() /
                 ("facemote-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

}  // namespace facemote::test
