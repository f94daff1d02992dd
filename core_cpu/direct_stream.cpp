#include "core_cpu/direct_stream.h"

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "core_cpu/error.h"

namespace facemote {
namespace {

// The file under `fd` again, with O_DIRECT, or none. Through /proc's link to the descriptor,
// which names the very file `fd` has open (checked), not a path anyone else can redirect.
UniqueFd openDirect(int fd) {
#if defined(__linux__)
  // Reopening through /proc checks the file's permissions, not `fd`'s mode: as root it would
  // open for writing a file `fd` has open read-only.
  const int mode = ::fcntl(fd, F_GETFL);
  if (mode < 0 || (mode & O_ACCMODE) == O_RDONLY) return UniqueFd();
  const std::string self = "/proc/self/fd/" + std::to_string(fd);
  UniqueFd direct(::open(self.c_str(), O_WRONLY | O_DIRECT | O_CLOEXEC));
  struct stat want {
  }, got{};
  if (direct.get() < 0 || ::fstat(fd, &want) != 0 || ::fstat(direct.get(), &got) != 0 ||
      want.st_dev != got.st_dev || want.st_ino != got.st_ino) {
    return UniqueFd();
  }
  return direct;
#else
  (void)fd;
  return UniqueFd();
#endif
}

}  // namespace

DirectStream::Mode DirectStream::defaultMode() {
  const char* value = std::getenv("FACEMOTE_DIRECT_IO");
  return value != nullptr && std::string_view(value) == "0" ? Mode::kBuffered : Mode::kDirect;
}

void DirectStream::FreeBuffer::operator()(char* p) const {
  std::free(p);
}

DirectStream::DirectStream(int fd, std::string path, Mode mode, std::uint64_t align)
    : fd_(fd), path_(std::move(path)), align_(align) {
  if (mode != Mode::kDirect) return;
  direct_ = openDirect(fd);
  if (!direct()) return;
  buffer_.reset(static_cast<char*>(std::aligned_alloc(kAlign, kBufferBytes)));
  if (!buffer_) direct_ = UniqueFd();  // no buffer: ordinary writes, which need none
}

DirectStream::~DirectStream() = default;

void DirectStream::write(std::uint64_t at, std::string_view bytes) {
  if (end_ != head_ && at != end_) flush();  // a gap (a shard's, a resume's): a new run
  if (end_ == head_) start_ = alignDown(at), head_ = end_ = at;
  while (!bytes.empty()) {
    if (!direct()) {  // kBuffered, or a direct write was refused: ordinary writes from here
      writeBuffered(end_, end_ + bytes.size(), bytes.data());
      return;
    }
    const std::size_t n = std::min<std::uint64_t>(kBufferBytes - (end_ - start_), bytes.size());
    std::memcpy(buffer_.get() + (end_ - start_), bytes.data(), n);
    end_ += n;
    bytes.remove_prefix(n);
    if (end_ - start_ == kBufferBytes) writeRun();  // full: end_ is aligned
  }
}

void DirectStream::flush() {
  if (end_ != head_) writeRun();
}

void DirectStream::writeRun() {
  const std::uint64_t body = std::min(alignUp(head_), end_);
  const std::uint64_t tail = std::max(alignDown(end_), body);
  writeBuffered(head_, body, buffer_.get() + (head_ - start_));
  writeDirect(body, tail);
  writeBuffered(tail, end_, buffer_.get() + (tail - start_));
  start_ = alignDown(end_);
  head_ = end_;
}

void DirectStream::writeBuffered(std::uint64_t from, std::uint64_t to, const char* data) {
  if (from == to) return;
  if (const int err = writeAll(fd_, {data, to - from}, static_cast<long long>(from)); err != 0)
    throw IoError(path_, "cannot write", err);
}

void DirectStream::writeDirect(std::uint64_t from, std::uint64_t to) {
  if (from == to) return;
  const char* data = buffer_.get() + (from - start_);
  if (direct()) {
    const int err = writeAll(direct_.get(), {data, to - from}, static_cast<long long>(from));
    if (err == 0) return;
    if (err != EINVAL) throw IoError(path_, "cannot write", err);
    direct_ = UniqueFd();  // a device whose blocks align_ does not cover: ordinary writes now
  }
  writeBuffered(from, to, data);
}

}  // namespace facemote
