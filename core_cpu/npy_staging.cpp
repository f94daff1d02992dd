#include "core_cpu/npy_staging.h"

#include <fcntl.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <vector>

#include <nlohmann/json.hpp>

#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/json_file.h"

namespace facemote {
namespace {

// At most this many arrays in a dataset.
constexpr std::size_t kMaxArrays = 64;

// A plain name of a .npy file: lower-case letters, digits and '_', then ".npy".
bool isArrayName(const std::string& name) {
  constexpr std::string_view kSuffix = ".npy";
  if (name.size() <= kSuffix.size() || name.size() > 64 || !name.ends_with(kSuffix)) return false;
  const std::string_view stem(name.data(), name.size() - kSuffix.size());
  return stem.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
}

// The arrays the staged dataset.json names, checked to be plain .npy names.
std::vector<std::string> stagedArrays(const std::string& text, const std::string& path) {
  const nlohmann::json dataset = parseJson(text, path);
  if (!dataset.is_object() || !dataset.contains("arrays") || !dataset["arrays"].is_object() ||
      dataset["arrays"].size() > kMaxArrays) {
    throw InputError(path, 0, "expected an object \"arrays\" of at most 64 arrays");
  }
  std::vector<std::string> names;
  for (const auto& [name, spec] : dataset["arrays"].items()) {
    if (!isArrayName(name)) {
      throw InputError(path, 0, "\"arrays\": '" + name + "' is not a plain .npy file name");
    }
    names.push_back(name);
  }
  return names;
}

// Links the staged array `name` over DIR/name: durable first, then a link beside the target,
// renamed over it (a link, a file or nothing there; never followed).
void publishArray(const Directory& root, const Directory& staging, const std::string& name) {
  {
    const UniqueFd fd(::openat(staging.fd(), name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC));
    if (fd.get() < 0) throw IoError(staging.pathOf(name), "cannot open", errno);
    if (::fsync(fd.get()) != 0) throw IoError(staging.pathOf(name), "cannot fsync", errno);
  }
  // One name whoever publishes: a killed finish's link is replaced by the next one's.
  const std::string temporary = "." + name + ".tmp-publish";
  ::unlinkat(root.fd(), temporary.c_str(), 0);
  if (::linkat(staging.fd(), name.c_str(), root.fd(), temporary.c_str(), 0) != 0) {
    throw IoError(root.pathOf(temporary), "cannot link the staged array here", errno);
  }
  if (::renameat(root.fd(), temporary.c_str(), root.fd(), name.c_str()) != 0) {
    const int err = errno;
    ::unlinkat(root.fd(), temporary.c_str(), 0);
    throw IoError(root.pathOf(name), "cannot rename the staged array over it", err);
  }
  // Where a killed publish had already put this array in place, both names are links to the one
  // staged file, and rename(2) then does nothing, leaving the temporary: remove it.
  ::unlinkat(root.fd(), temporary.c_str(), 0);
}

}  // namespace

std::string npyJournalLine(std::size_t job, const std::string& hash) {
  return "{\"job\":" + std::to_string(job) + ",\"output\":\"" + std::string(kOutputsArray) +
         "\",\"hash\":\"" + hash + "\"}\n";
}

void JobHashTally::add(std::size_t job, std::string_view hash) {
  ++count_;
  sum_ += XXH3_64bits_withSeed(hash.data(), hash.size(), job);
}

bool rowsHold(const SharedNpyFile& outputs, std::uint64_t first, std::uint64_t rows,
              const std::string& hash) {
  const std::uint64_t columns = outputs.shape().size() == 2 ? outputs.shape()[1] : 0;
  if (columns == 0 || first > outputs.shape()[0] || rows > outputs.shape()[0] - first) return false;
  return outputs.hashOf(first * columns, rows * columns) == hash;
}

void publishStaging(const Directory& root) {
  const Directory staging = root.sub(kStagingDir, false);
  const std::optional<std::string> text = readFileAt(staging, kDatasetFile, kMaxDatasetFile);
  if (!text) throw InputError(staging.pathOf(kDatasetFile), 0, "missing");
  for (const std::string& name : stagedArrays(*text, staging.pathOf(kDatasetFile))) {
    publishArray(root, staging, name);
  }
  if (const int err = root.sync(); err != 0) throw IoError(root.path(), "cannot fsync", err);
  // Last: its presence says every array is in place.
  writeFileAt(root, kDatasetFile, *text);
  removeStaging(root);
}

void removeStaging(const Directory& root) {
  if (!existsAt(root, kStagingDir)) return;
  const Directory staging = root.sub(kStagingDir, false);
  std::vector<std::string> names;
  forEachName(staging, [&](const std::string& name) { names.push_back(name); });
  for (const std::string& name : names) {
    if (::unlinkat(staging.fd(), name.c_str(), 0) != 0 && errno != ENOENT) {
      throw IoError(staging.pathOf(name), "cannot remove", errno);
    }
  }
  if (::unlinkat(root.fd(), std::string(kStagingDir).c_str(), AT_REMOVEDIR) != 0 &&
      errno != ENOENT) {
    throw IoError(root.pathOf(kStagingDir), "cannot remove", errno);
  }
  if (const int err = root.sync(); err != 0) throw IoError(root.path(), "cannot fsync", err);
}

}  // namespace facemote
