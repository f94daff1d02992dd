// NpyFileWriter: a temporary laid out at its full size, slices written in place with pwrite,
// then fsync and rename, as writeFileAtomic (atomic_file.cpp) does for whole files.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "core_cpu/npy_file.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error(path + ": " + what + ": " +
                           std::error_code(err, std::generic_category()).message());
}

// ".NAME.tmp-PID-N" beside the target, the scheme of atomic_file.cpp (to be shared with it once
// its rewrite lands): same file system, so the rename is atomic; unique per process and call.
std::string temporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const std::string name = "." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                           "-" + std::to_string(counter++);
  return (target.parent_path() / name).string();
}

// Writes all `size` bytes at `offset`, retrying short writes and EINTR; returns 0 or the errno.
int pwriteAll(int fd, const char* data, std::uint64_t size, std::uint64_t offset) {
  while (size > 0) {
    const ssize_t n =
        ::pwrite(fd, data, static_cast<std::size_t>(size), static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    data += n;
    size -= static_cast<std::uint64_t>(n);
    offset += static_cast<std::uint64_t>(n);
  }
  return 0;
}

void syncDirectory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the file itself is durable already
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

int reserveFileSize(int fd, std::uint64_t size) {
  if (::fallocate(fd, 0, 0, static_cast<off_t>(size)) == 0) return 0;
  if (errno != EOPNOTSUPP && errno != ENOSYS) return errno;
  return ::ftruncate(fd, static_cast<off_t>(size)) == 0 ? 0 : errno;
}

NpyFileWriter::NpyFileWriter(std::string path, NpyDtype dtype, std::vector<std::uint64_t> shape)
    : path_(std::move(path)), dtype_(dtype), shape_(std::move(shape)) {
  elements_ = npyElementCount(shape_, dtype_, path_);
  const std::string header = npyHeader(dtype_, shape_);
  dataOffset_ = header.size();
  const fs::path target(path_);
  if (!target.has_filename()) fail(path_, "expected a file name", EINVAL);
  temporary_ = temporaryPathFor(target);
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) fail(path_, "cannot create temporary file " + temporary_, errno);
  const std::uint64_t size = dataOffset_ + elements_ * npyItemSize(dtype_);
  int err = reserveFileSize(fd_, size);
  const std::string step = err ? "cannot reserve " + std::to_string(size) + " bytes for "
                               : "cannot write the header of ";
  if (err == 0) err = pwriteAll(fd_, header.data(), header.size(), 0);
  if (err != 0) {
    removeTemporary();
    fail(path_, step + temporary_, err);
  }
}

NpyFileWriter::~NpyFileWriter() {
  removeTemporary();
}

NpyFileWriter::NpyFileWriter(NpyFileWriter&& other) noexcept
    : path_(std::move(other.path_)),
      temporary_(std::move(other.temporary_)),
      dtype_(other.dtype_),
      shape_(std::move(other.shape_)),
      elements_(other.elements_),
      dataOffset_(other.dataOffset_),
      fd_(other.fd_) {
  other.fd_ = -1;
}

void NpyFileWriter::writeElements(NpyDtype type, std::uint64_t offset, const void* data,
                                  std::uint64_t count) {
  if (fd_ < 0) throw std::logic_error(path_ + ": write after commit");
  if (type != dtype_) {
    throw std::logic_error(path_ + ": writing " + std::string(npyDescr(type)) + " values to a " +
                           std::string(npyDescr(dtype_)) + " array");
  }
  if (offset > elements_ || count > elements_ - offset) {
    throw std::logic_error(path_ + ": elements " + std::to_string(offset) + " + " +
                           std::to_string(count) + " past the end, " + std::to_string(elements_));
  }
  const std::size_t size = npyItemSize(dtype_);
  const int err =
      pwriteAll(fd_, static_cast<const char*>(data), count * size, dataOffset_ + offset * size);
  if (err != 0) fail(path_, "cannot write temporary file " + temporary_, err);
}

void NpyFileWriter::commit() {
  if (fd_ < 0) throw std::logic_error(path_ + ": commit after commit");
  std::string step;
  int err = 0;
  if (::fsync(fd_) != 0) {
    err = errno;
    step = "cannot fsync temporary file " + temporary_;
  }
  if (::close(fd_) != 0 && err == 0) {
    err = errno;
    step = "cannot close temporary file " + temporary_;
  }
  fd_ = -1;
  if (err == 0 && ::rename(temporary_.c_str(), path_.c_str()) != 0) {
    err = errno;
    step = "cannot rename temporary file " + temporary_ + " over it";
  }
  if (err != 0) {
    ::unlink(temporary_.c_str());
    fail(path_, step, err);
  }
  syncDirectory(fs::path(path_).parent_path());
}

void NpyFileWriter::removeTemporary() noexcept {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
  fd_ = -1;
}

}  // namespace facemote
