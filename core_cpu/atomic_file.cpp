// writeFileAtomic: temporary file in the target's directory, fsync, rename over the target.
// AtomicBatch: the same for many files, made durable together.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <system_error>

#include "core_cpu/atomic_batch.h"
#include "core_cpu/fap_io.h"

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

// Writes `content` to a new temporary beside `path` (fsynced when `sync`) and returns its path;
// on a failure removes it and throws naming `path` and the step.
fs::path writeTemporary(const std::string& path, std::string_view content, bool sync) {
  const fs::path target(path);
  if (!target.has_filename()) fail(path, "expected a file name", EINVAL);
  fs::path tmp = temporaryPathFor(target);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, "cannot create temporary file " + tmp.string(), errno);
  std::string step = "cannot write temporary file";
  int err = writeAll(fd, content);
  if (err == 0 && sync && ::fsync(fd) != 0) {
    err = errno;
    step = "cannot fsync temporary file";
  }
  if (::close(fd) != 0 && err == 0) {
    err = errno;
    step = "cannot close temporary file";
  }
  if (err != 0) {
    ::unlink(tmp.c_str());
    fail(path, step, err);
  }
  return tmp;
}

// Writes back every dirty page of each filesystem the `dirs` are on (syncfs: one flush each);
// returns 0 or the errno.
int syncFilesystems(const std::set<fs::path>& dirs) {
  std::set<dev_t> done;
  for (const fs::path& dir : dirs) {
    int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return errno;
    struct stat st {};
    int err = ::fstat(fd, &st) != 0 ? errno : 0;
    if (err == 0 && done.insert(st.st_dev).second && ::syncfs(fd) != 0) err = errno;
    ::close(fd);
    if (err != 0) return err;
  }
  return 0;
}

}  // namespace

void writeFileAtomic(const std::string& path, std::string_view content) {
  const fs::path target(path);
  const fs::path tmp = writeTemporary(path, content, true);
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot rename temporary file over it", err);
  }
  syncDirectory(target.parent_path());
}

AtomicBatch::~AtomicBatch() {
  discard();
}

void AtomicBatch::add(const std::string& path, std::string_view content) {
  fs::path tmp = writeTemporary(path, content, false);  // the commit syncs the whole batch
  pending_.push_back({std::move(tmp), fs::path(path)});
}

void AtomicBatch::commit() {
  landed_ = 0;
  if (pending_.empty()) return;
  std::set<fs::path> dirs;
  for (const Pending& p : pending_) dirs.insert(p.target.parent_path());
  if (const int err = syncFilesystems(dirs); err != 0) {
    const std::string first = pending_.front().target.string();
    discard();
    fail(first, "cannot sync the batch of " + std::to_string(dirs.size()) + " directories", err);
  }
  for (const Pending& p : pending_) {
    if (::rename(p.temporary.c_str(), p.target.c_str()) != 0) {
      const int err = errno;
      const std::string target = p.target.string();
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(landed_));
      discard();
      for (const fs::path& dir : dirs) syncDirectory(dir);  // the renames that were made
      fail(target, "cannot rename temporary file over it", err);
    }
    ++landed_;
  }
  pending_.clear();
  for (const fs::path& dir : dirs) syncDirectory(dir);  // makes the renames durable
}

void AtomicBatch::discard() noexcept {
  for (const Pending& p : pending_) ::unlink(p.temporary.c_str());
  pending_.clear();
}

}  // namespace facemote
