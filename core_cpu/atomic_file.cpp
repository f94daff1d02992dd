// writeFileAtomic: temporary file in the target's directory, fsync, rename over the target.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "fap_io.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error(path + ": " + what + ": " +
                           std::error_code(err, std::generic_category()).message());
}

// Writes all of `content`, retrying short writes and EINTR; returns 0 or the errno.
int writeAll(int fd, std::string_view content) {
  while (!content.empty()) {
    ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    content.remove_prefix(static_cast<size_t>(n));
  }
  return 0;
}

// ".NAME.tmp-PID-N" beside the target: same filesystem, so rename is atomic; unique per process
// and call, so concurrent writers never share a temporary.
fs::path temporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  std::string name = "." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                     std::to_string(counter++);
  return target.parent_path() / name;
}

// Makes the rename itself durable. Best effort: the new content is already in place.
void syncDirectory(const fs::path& dir) {
  int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void writeFileAtomic(const std::string& path, std::string_view content) {
  fs::path target(path);
  if (!target.has_filename()) fail(path, "expected a file name", EINVAL);
  fs::path tmp = temporaryPathFor(target);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, "cannot create temporary file " + tmp.string(), errno);
  std::string step = "cannot write temporary file";
  int err = writeAll(fd, content);
  if (err == 0 && ::fsync(fd) != 0) {
    err = errno;
    step = "cannot fsync temporary file";
  }
  if (::close(fd) != 0 && err == 0) {
    err = errno;
    step = "cannot close temporary file";
  }
  if (err == 0 && ::rename(tmp.c_str(), target.c_str()) != 0) {
    err = errno;
    step = "cannot rename temporary file over it";
  }
  if (err != 0) {
    ::unlink(tmp.c_str());
    fail(path, step, err);
  }
  syncDirectory(target.parent_path());
}

}  // namespace facemote
