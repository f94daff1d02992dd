// SharedNpyFile: an array created whole under a temporary and linked to its name (link(2) fails
// when the name exists, so of processes creating it at once exactly one wins), or opened as
// another process made it.
#include "core_cpu/npy_shared.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <stdexcept>

#include "core_cpu/content_hash.h"
#include "core_cpu/error.h"

namespace facemote {
namespace {

// The largest header read back: version 1.0's 16-bit length and its preamble.
constexpr std::size_t kMaxHeader = 10 + 0xFFFF;

UniqueFd openNoFollow(const Directory& dir, const std::string& name, int flags) {
  UniqueFd fd(::openat(dir.fd(), name.c_str(), flags | O_NOFOLLOW | O_CLOEXEC));
  if (fd.get() < 0) {
    const int err = errno;
    if (err == ELOOP) {
      throw InputError(dir.pathOf(name), 0, "is a symbolic link; refusing to use it");
    }
    if (err != ENOENT) throw IoError(dir.pathOf(name), "cannot open", err);
    return fd;
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw IoError(dir.pathOf(name), "cannot stat", errno);
  if (!S_ISREG(st.st_mode)) throw InputError(dir.pathOf(name), 0, "is not a regular file");
  return fd;
}

// The header of the open file, and a check that its size is header plus values.
NpyHeader readHeader(int fd, const std::string& path) {
  std::string bytes(kMaxHeader, '\0');
  const ssize_t n = ::pread(fd, bytes.data(), bytes.size(), 0);
  if (n < 0) throw IoError(path, "cannot read", errno);
  bytes.resize(static_cast<std::size_t>(n));
  NpyHeader header = parseNpyHeader(bytes, path);
  const std::uint64_t size = header.dataOffset + npyElementCount(header.shape, header.dtype, path) *
                                                     npyItemSize(header.dtype);
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw IoError(path, "cannot stat", errno);
  if (static_cast<std::uint64_t>(st.st_size) != size) {
    throw InputError(path, 0,
                     "expected " + std::to_string(size) +
                         " bytes for its header and values, found " + std::to_string(st.st_size));
  }
  return header;
}

std::string temporaryName(const std::string& name) {
  static std::atomic<unsigned> counter{0};
  return "." + name + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// Removes the temporary unless released: a failed or losing creator leaves nothing.
struct TemporaryName {
  const Directory& dir;
  std::string name;
  ~TemporaryName() { ::unlinkat(dir.fd(), name.c_str(), 0); }
};

}  // namespace

SharedNpyFile::SharedNpyFile(UniqueFd fd, std::string path, NpyDtype dtype,
                             std::vector<std::uint64_t> shape)
    : fd_(std::move(fd)), path_(std::move(path)), dtype_(dtype), shape_(std::move(shape)) {
  elements_ = npyElementCount(shape_, dtype_, path_);
  dataOffset_ = npyHeader(dtype_, shape_).size();
}

SharedNpyFile SharedNpyFile::openOrCreate(const Directory& dir, const std::string& name,
                                          NpyDtype dtype, std::vector<std::uint64_t> shape,
                                          const Fill& fill) {
  const std::string path = dir.pathOf(name);
  const std::string header = npyHeader(dtype, shape);
  for (;;) {
    if (UniqueFd fd = openNoFollow(dir, name, O_RDWR); fd.get() >= 0) {
      const NpyHeader found = readHeader(fd.get(), path);
      if (found.dtype != dtype || found.shape != shape) {
        throw InputError(path, 0,
                         "holds another array than this run lays out (expected " +
                             std::string(npyDescr(dtype)) + " of " +
                             std::to_string(shape.empty() ? 0 : shape[0]) +
                             " rows); give a new directory");
      }
      return SharedNpyFile(std::move(fd), path, dtype, std::move(shape));
    }
    const TemporaryName temporary{dir, temporaryName(name)};
    UniqueFd fd(::openat(dir.fd(), temporary.name.c_str(),
                         O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666));
    if (fd.get() < 0) throw IoError(dir.pathOf(temporary.name), "cannot create", errno);
    SharedNpyFile file(std::move(fd), path, dtype, shape);
    const std::uint64_t size = file.dataOffset_ + file.elements_ * npyItemSize(dtype);
    if (const int err = reserveFileSize(file.fd_.get(), size); err != 0) {
      throw IoError(dir.pathOf(temporary.name), "cannot reserve " + std::to_string(size) + " bytes",
                    err);
    }
    if (const int err = writeAll(file.fd_.get(), header, 0); err != 0) {
      throw IoError(dir.pathOf(temporary.name), "cannot write", err);
    }
    file.fillThroughStream(fill);
    if (::fsync(file.fd_.get()) != 0) {
      throw IoError(dir.pathOf(temporary.name), "cannot fsync", errno);
    }
    if (::linkat(dir.fd(), temporary.name.c_str(), dir.fd(), name.c_str(), 0) == 0) {
      dir.sync();
      return file;
    }
    if (errno != EEXIST) throw IoError(path, "cannot link the new array to its name", errno);
    // Another process made it first: open that one.
  }
}

SharedNpyFile SharedNpyFile::openExisting(const Directory& dir, const std::string& name) {
  UniqueFd fd = openNoFollow(dir, name, O_RDONLY);
  if (fd.get() < 0) throw InputError(dir.pathOf(name), 0, "missing");
  NpyHeader header = readHeader(fd.get(), dir.pathOf(name));
  return SharedNpyFile(std::move(fd), dir.pathOf(name), header.dtype, std::move(header.shape));
}

void SharedNpyFile::checkRange(std::uint64_t offset, std::uint64_t count) const {
  if (offset > elements_ || count > elements_ - offset) {
    throw std::logic_error(path_ + ": elements " + std::to_string(offset) + " + " +
                           std::to_string(count) + " past the end, " + std::to_string(elements_));
  }
}

void SharedNpyFile::fillThroughStream(const Fill& fill) {
  DirectStream stream = this->stream();
  struct Filling {  // write() goes through `stream` until the fill returns or throws
    SharedNpyFile& file;
    ~Filling() { file.filling_ = nullptr; }
  } filling{*this};
  filling_ = &stream;
  fill(*this);
  stream.flush();
}

std::uint64_t SharedNpyFile::byteOffsetOf(std::uint64_t offset, std::uint64_t count) const {
  checkRange(offset, count);
  return dataOffset_ + offset * npyItemSize(dtype_);
}

void SharedNpyFile::writeElements(NpyDtype type, std::uint64_t offset, const void* data,
                                  std::uint64_t count) {
  if (type != dtype_) {
    throw std::logic_error(path_ + ": writing " + std::string(npyDescr(type)) + " values to a " +
                           std::string(npyDescr(dtype_)) + " array");
  }
  const std::uint64_t at = byteOffsetOf(offset, count);
  const std::string_view bytes(static_cast<const char*>(data), count * npyItemSize(dtype_));
  if (filling_ != nullptr) {
    filling_->write(at, bytes);
    return;
  }
  if (const int err = writeAll(fd_.get(), bytes, static_cast<long long>(at)); err != 0) {
    throw IoError(path_, "cannot write", err);
  }
}

void SharedNpyFile::readBytes(std::uint64_t offset, std::uint64_t count, char* out) const {
  checkRange(offset, count);
  const std::size_t size = npyItemSize(dtype_);
  std::uint64_t left = count * size;
  std::uint64_t at = dataOffset_ + offset * size;
  while (left > 0) {
    const ssize_t n = ::pread(fd_.get(), out, left, static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw IoError(path_, "cannot read", n < 0 ? errno : EIO);
    out += n;
    left -= static_cast<std::uint64_t>(n);
    at += static_cast<std::uint64_t>(n);
  }
}

std::string SharedNpyFile::hashOf(std::uint64_t offset, std::uint64_t count) const {
  checkRange(offset, count);
  constexpr std::uint64_t kChunk = 1 << 16;
  const std::uint64_t perChunk = std::max<std::uint64_t>(1, kChunk / npyItemSize(dtype_));
  std::vector<char> buffer(perChunk * npyItemSize(dtype_));
  ContentHasher hasher;
  for (std::uint64_t done = 0; done < count;) {
    const std::uint64_t n = std::min(perChunk, count - done);
    readBytes(offset + done, n, buffer.data());
    hasher.update({buffer.data(), n * npyItemSize(dtype_)});
    done += n;
  }
  return hasher.hash();
}

void SharedNpyFile::sync() const {
  // An error startWriteback's wait saw is this file's error state, which that wait consumed: it
  // is reported here, where fdatasync would otherwise miss it.
  if (writebackError_ != 0) throw IoError(path_, "cannot write back", writebackError_);
  if (::fdatasync(fd_.get()) != 0) throw IoError(path_, "cannot fdatasync", errno);
}

void SharedNpyFile::startWriteback() const {
#if defined(__linux__)
  // The whole file: waits for the writeback the last call started, starts it for every page
  // dirtied since, then drops the pages written back (clean; dirty ones stay), so that the next
  // writes reuse them (docs/performance.md, "The page cache kept small").
  if (::sync_file_range(fd_.get(), 0, 0, SYNC_FILE_RANGE_WAIT_BEFORE | SYNC_FILE_RANGE_WRITE) !=
      0) {
    if (writebackError_ == 0) writebackError_ = errno;
    return;
  }
  ::posix_fadvise(fd_.get(), 0, 0, POSIX_FADV_DONTNEED);  // best effort: only a cache
#endif
}

}  // namespace facemote
