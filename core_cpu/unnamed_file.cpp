#include "core_cpu/unnamed_file.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>

#include "core_cpu/error.h"

namespace facemote {
namespace {

std::atomic<long> openFiles{0};        // unnamed files open now, in the whole process
std::atomic<bool> unavailable{false};  // set once open or /proc said they cannot be used

// Half the process's soft descriptor limit: what unnamed files may hold at most.
long descriptorBudget() {
  static const long budget = [] {
    rlimit limit{};
    if (::getrlimit(RLIMIT_NOFILE, &limit) != 0) return 0L;
    return limit.rlim_cur == RLIM_INFINITY ? 1L << 20 : static_cast<long>(limit.rlim_cur / 2);
  }();
  return budget;
}

std::string procPath(int fd) {
  return "/proc/self/fd/" + std::to_string(fd);
}

// Whether /proc/self/fd names the file `fd` (link() goes through it); asked once, of the first.
bool procNames(int fd) {
  static const bool names = [fd] {
    struct stat viaProc {
    }, direct{};
    return ::stat(procPath(fd).c_str(), &viaProc) == 0 && ::fstat(fd, &direct) == 0 &&
           viaProc.st_dev == direct.st_dev && viaProc.st_ino == direct.st_ino;
  }();
  return names;
}

}  // namespace

UnnamedFile::~UnnamedFile() {
  close();
}

UnnamedFile& UnnamedFile::operator=(UnnamedFile&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::move(other.fd_);
  }
  return *this;
}

void UnnamedFile::close() {
  if (!valid()) return;
  fd_.close();  // nothing to report: the file was either linked already or is not wanted
  openFiles.fetch_sub(1, std::memory_order_relaxed);
}

UnnamedFile UnnamedFile::open(const Directory& dir, const std::string& target) {
  if (unavailable.load(std::memory_order_relaxed)) return {};
  if (openFiles.fetch_add(1, std::memory_order_relaxed) >= descriptorBudget()) {
    openFiles.fetch_sub(1, std::memory_order_relaxed);
    return {};
  }
  UniqueFd fd(::openat(dir.fd(), ".", O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666));
  const int err = fd.get() < 0 ? errno : 0;
  if (err != 0 || !procNames(fd.get())) {
    openFiles.fetch_sub(1, std::memory_order_relaxed);
    if (err == EMFILE || err == ENFILE) return {};  // a named temporary holds no descriptor
    // EOPNOTSUPP: not on this file system; EISDIR, EINVAL: a kernel without O_TMPFILE.
    if (err == 0 || err == EOPNOTSUPP || err == EISDIR || err == EINVAL) {
      unavailable.store(true, std::memory_order_relaxed);
      return {};
    }
    throw IoError(dir.pathOf(target),
                  "cannot create temporary file in " + (dir.path().empty() ? "." : dir.path()),
                  err);
  }
  return UnnamedFile(std::move(fd));
}

int UnnamedFile::link(const Directory& dir, const std::string& name) const {
  // AT_SYMLINK_FOLLOW: /proc/self/fd/N leads to the file itself. Nothing at `name` is followed.
  const std::string source = procPath(fd());
  return ::linkat(AT_FDCWD, source.c_str(), dir.fd(), name.c_str(), AT_SYMLINK_FOLLOW) == 0 ? 0
                                                                                            : errno;
}

}  // namespace facemote
