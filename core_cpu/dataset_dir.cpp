#include "core_cpu/dataset_dir.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <memory>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"

namespace facemote {

std::string manifestName(const Shard& shard) {
  if (shard.count <= 1) return std::string(kManifestFile);
  return "manifest." + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) +
         ".jsonl";
}

namespace {

// N of "manifest.K-of-N.jsonl" (K < N); nullopt for any other name.
std::optional<std::size_t> shardCountOf(std::string_view name) {
  constexpr std::string_view kPrefix = "manifest.", kSuffix = ".jsonl";
  if (name.size() <= kPrefix.size() + kSuffix.size() || !name.starts_with(kPrefix) ||
      !name.ends_with(kSuffix)) {
    return std::nullopt;
  }
  const std::string_view middle =
      name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
  const std::size_t of = middle.find("-of-");
  if (of == std::string_view::npos) return std::nullopt;
  std::size_t k = 0, n = 0;
  const auto number = [](std::string_view text, std::size_t& value) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return !text.empty() && ec == std::errc() && end == text.data() + text.size();
  };
  if (!number(middle.substr(0, of), k) || !number(middle.substr(of + 4), n) || k >= n ||
      n > kMaxShards || manifestName({k, n}) != name) {
    return std::nullopt;
  }
  return n;
}

}  // namespace

void forEachName(const Directory& dir, const std::function<void(const std::string&)>& each) {
  std::unique_ptr<DIR, int (*)(DIR*)> stream(::fdopendir(::dup(dir.fd())), ::closedir);
  if (!stream) throw IoError(dir.path(), "cannot list", errno);
  ::rewinddir(stream.get());  // the dup shares the offset an earlier listing left
  while (const dirent* entry = ::readdir(stream.get())) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") each(name);
  }
}

std::optional<std::size_t> shardCountIn(const Directory& dir) {
  std::optional<std::size_t> count;
  forEachName(dir, [&](const std::string& name) {
    const std::optional<std::size_t> n = shardCountOf(name);
    if (n && count && *n != *count) {
      throw InputError(dir.path(), 0,
                       "holds the manifests of two splits of the run, into " +
                           std::to_string(*count) + " and " + std::to_string(*n) +
                           " shards; give every shard the same N");
    }
    if (n) count = n;
  });
  return count;
}

void markComplete(const Directory& dir, std::size_t jobs) {
  writeFileAt(dir, kCompleteFile, "{\"jobs\":" + std::to_string(jobs) + ",\"complete\":true}\n");
}

bool existsAt(const Directory& dir, std::string_view name) {
  struct stat st {};
  return ::fstatat(dir.fd(), std::string(name).c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
}

std::optional<std::string> readFileAt(const Directory& dir, std::string_view name,
                                      std::size_t limit) {
  const std::string shown = dir.pathOf(name);
  UniqueFd fd(::openat(dir.fd(), std::string(name).c_str(),
                       O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) {
    const int err = errno;
    if (err == ENOENT) return std::nullopt;
    if (err == ELOOP) throw InputError(shown, 0, "is a symbolic link; refusing to read through it");
    throw IoError(shown, "cannot open", err);
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw IoError(shown, "cannot stat", errno);
  if (!S_ISREG(st.st_mode)) throw InputError(shown, 0, "is not a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > limit) {
    throw InputError(shown, 0, "is larger than " + std::to_string(limit) + " bytes");
  }
  std::string content(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < content.size()) {
    const ssize_t n = ::read(fd.get(), content.data() + got, content.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw IoError(shown, "cannot read", errno);
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  content.resize(got);
  return content;
}

void writeFileAt(const Directory& dir, std::string_view name, std::string_view content) {
  writeFileAtomic(dir.pathOf(name), content);
}

bool removeFileAt(const Directory& dir, std::string_view name) {
  return ::unlinkat(dir.fd(), std::string(name).c_str(), 0) == 0;
}

}  // namespace facemote
