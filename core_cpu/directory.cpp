#include "core_cpu/directory.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "core_cpu/error.h"
#include "core_cpu/output_guard.h"

namespace facemote {
namespace {

// Why the entry `name` in `dirFd` cannot be opened as a directory, when the reason is the
// user's (a link or a file in the way); "" when it is not.
std::string notADirectoryReason(int dirFd, const std::string& name) {
  struct stat st {};
  if (::fstatat(dirFd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return "";
  return unusableDirectoryReason(st.st_mode);
}

}  // namespace

UniqueFd::~UniqueFd() {
  close();
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

int UniqueFd::close() {
  if (fd_ < 0) return 0;
  const int result = ::close(std::exchange(fd_, -1));
  return result == 0 ? 0 : errno;
}

IoError::IoError(const std::string& path, const std::string& what, int err)
    : IoError(path + ": " + what + ": " + std::error_code(err, std::generic_category()).message(),
              err) {}

IoError IoError::after(const std::exception& before) const {
  return IoError(std::string(before.what()) + "; then " + what(), err_);
}

bool IoError::diskFull() const {
  return err_ == ENOSPC || err_ == EDQUOT;
}

bool isDiskFull(const std::exception& e) {
  const auto* io = dynamic_cast<const IoError*>(&e);
  return io != nullptr && io->diskFull();
}

int writeAll(int fd, std::string_view content, long long offset) {
  while (!content.empty()) {
    const ssize_t n = offset < 0 ? ::write(fd, content.data(), content.size())
                                 : ::pwrite(fd, content.data(), content.size(), offset);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    content.remove_prefix(static_cast<std::size_t>(n));
    if (offset >= 0) offset += n;
  }
  return 0;
}

Directory Directory::open(const std::string& path) {
  UniqueFd fd(::open(path.empty() ? "." : path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) {
    const int err = errno;
    throw IoError(path, "cannot open the directory", err);
  }
  return Directory(std::move(fd), path);
}

Directory Directory::sub(std::string_view relative, bool create) const {
  Directory dir(UniqueFd(::dup(fd())), path_);
  if (dir.fd() < 0) {
    const int err = errno;
    throw IoError(path_, "cannot open the directory", err);
  }
  while (!relative.empty()) {
    const std::size_t slash = relative.find('/');
    const std::string name(relative.substr(0, slash));
    relative = slash == std::string_view::npos ? "" : relative.substr(slash + 1);
    if (name.empty() || name == ".") continue;
    const std::string shown = dir.pathOf(name);
    if (name == "..") throw InputError(shown, 0, "leads out of " + dir.path_);
    if (create && ::mkdirat(dir.fd(), name.c_str(), 0777) != 0 && errno != EEXIST) {
      const int err = errno;
      throw IoError(shown, "cannot create the directory", err);
    }
    UniqueFd next(
        ::openat(dir.fd(), name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (next.get() < 0) {
      const int err = errno;
      if (const std::string reason = notADirectoryReason(dir.fd(), name); !reason.empty()) {
        throw InputError(shown, 0, reason);
      }
      throw IoError(shown, "cannot open the directory", err);
    }
    dir = Directory(std::move(next), shown);
  }
  return dir;
}

std::string Directory::pathOf(std::string_view name) const {
  if (path_.empty()) return std::string(name);
  return path_ + (path_.back() == '/' ? "" : "/") + std::string(name);
}

int Directory::sync() const {
  return ::fsync(fd()) == 0 ? 0 : errno;
}

}  // namespace facemote
