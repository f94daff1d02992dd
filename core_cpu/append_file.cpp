#include "core_cpu/append_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "core_cpu/error.h"

namespace facemote {

AppendFile AppendFile::create(const Directory& dir, const std::string& name) {
  UniqueFd fd(
      ::openat(dir.fd(), name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666));
  if (fd.get() < 0) {
    const int err = errno;
    throw IoError(dir.pathOf(name), "cannot create", err);
  }
  return AppendFile(std::move(fd), dir.pathOf(name));
}

AppendFile AppendFile::openExisting(const Directory& dir, const std::string& name) {
  UniqueFd fd(::openat(dir.fd(), name.c_str(), O_WRONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) {
    const int err = errno;
    if (err == ELOOP) throw InputError(dir.pathOf(name), 0, "is a symbolic link");
    throw IoError(dir.pathOf(name), "cannot open", err);
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw IoError(dir.pathOf(name), "cannot stat", errno);
  if (!S_ISREG(st.st_mode)) throw InputError(dir.pathOf(name), 0, "is not a regular file");
  AppendFile file(std::move(fd), dir.pathOf(name));
  file.size_ = static_cast<std::uint64_t>(st.st_size);
  return file;
}

AppendFile::~AppendFile() {
  if (fd_.get() >= 0 && allocatedEnd_ > size_) {
    ::ftruncate(fd_.get(), static_cast<off_t>(size_));  // frees the blocks past the end
  }
}

void AppendFile::reserve(std::size_t bytes) {
  if (!canReserve_ || bytes == 0) return;
  const std::uint64_t offset = size_ + reserved_;
  const std::uint64_t end = offset + bytes;
  if (end <= allocatedEnd_) {  // in the block the last call allocated: no call (one a line before)
    reserved_ += bytes;
    return;
  }
  // To the end of its block: the file system allocates whole blocks anyway, so the same space is
  // set aside as for `bytes` alone.
  const std::uint64_t blockEnd = (end + kBlockBytes - 1) / kBlockBytes * kBlockBytes;
  int result;
  do {
    result = ::fallocate(fd_.get(), FALLOC_FL_KEEP_SIZE, static_cast<off_t>(offset),
                         static_cast<off_t>(blockEnd - offset));
  } while (result != 0 && errno == EINTR);
  if (result != 0) {
    const int err = errno;
    if (err == EOPNOTSUPP || err == ENOSYS) {
      canReserve_ = false;
      return;
    }
    throw IoError(path_, "cannot reserve space for " + std::to_string(bytes) + " bytes", err);
  }
  reserved_ += bytes;
  allocatedEnd_ = blockEnd;
}

void AppendFile::append(std::string_view text) {
  const int err = writeAll(fd_.get(), text, static_cast<long long>(size_));
  if (err == 0) {
    size_ += text.size();
    reserved_ -= std::min<std::uint64_t>(reserved_, text.size());
    return;
  }
  // Whatever part of `text` reached the file goes; so does the reservation past the end.
  const bool cut = ::ftruncate(fd_.get(), static_cast<off_t>(size_)) == 0;
  reserved_ = 0;
  allocatedEnd_ = 0;
  throw IoError(path_,
                "cannot append " + std::to_string(text.size()) + " bytes" +
                    (cut ? "" : " (and cannot cut the file back to its last whole append)"),
                err);
}

}  // namespace facemote
