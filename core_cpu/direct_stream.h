#pragma once
// Writes one file's slices, given by one thread and mostly in file order (a NumPy dataset's rows,
// job after job), with O_DIRECT where the file system takes it: the bytes go from one reused,
// aligned buffer to the disk instead of into fresh page-cache pages, which on the machines
// measured cost more CPU than making the rows (docs/performance.md, "The rows with O_DIRECT").
//
//   DirectStream stream(fd, path);
//   stream.write(at, bytes);  // buffered here until a whole buffer or a gap
//   stream.flush();           // now in the file; fdatasync(fd) makes it durable
//
// O_DIRECT writes whole aligned blocks, so the partial blocks at the ends of a run of contiguous
// slices go through `fd`'s ordinary writes: a block another writer shares (a shard's neighbour,
// another run of this one) is never written whole.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "core_cpu/directory.h"

namespace facemote {

class DirectStream {
 public:
  enum class Mode { kDirect, kBuffered };
  // The block size O_DIRECT offsets, sizes and memory are aligned to by default: every Linux
  // block device's logical block size divides it.
  static constexpr std::uint64_t kAlign = 4096;
  static constexpr std::size_t kBufferBytes = 4u << 20;
  // kBuffered when the environment sets FACEMOTE_DIRECT_IO=0 (a file system whose O_DIRECT is
  // slow or broken, or a comparison), else kDirect.
  static Mode defaultMode();

  // `fd`: the file, open for writing (it stays the caller's); `path` names it in errors. With
  // kDirect a second descriptor opens the same file with O_DIRECT; where that is refused (tmpfs
  // before Linux 6.6, no /proc) or a direct write is (EINVAL: a block larger than `align`),
  // everything goes through `fd`, as with kBuffered. `align` divides kBufferBytes; tests give 1
  // to see a direct write refused.
  DirectStream(int fd, std::string path, Mode mode = defaultMode(), std::uint64_t align = kAlign);
  // Writes nothing: what flush() did not write was never reported written.
  ~DirectStream();
  DirectStream(const DirectStream&) = delete;
  DirectStream& operator=(const DirectStream&) = delete;

  // Takes `bytes` for file offset `at`; slices given must not overlap. Throws IoError.
  void write(std::uint64_t at, std::string_view bytes);
  // Writes everything taken so far into the file (not yet durable). Throws IoError.
  void flush();
  // Whether writes go through O_DIRECT (false once a direct write was refused).
  bool direct() const { return direct_.get() >= 0; }

 private:
  struct FreeBuffer {
    void operator()(char* p) const;
  };
  void writeRun();
  void writeBuffered(std::uint64_t from, std::uint64_t to, const char* data);
  void writeDirect(std::uint64_t from, std::uint64_t to);

  std::uint64_t alignDown(std::uint64_t at) const { return at / align_ * align_; }
  std::uint64_t alignUp(std::uint64_t at) const { return alignDown(at + align_ - 1); }

  int fd_;
  std::string path_;
  std::uint64_t align_;
  UniqueFd direct_;
  std::unique_ptr<char, FreeBuffer> buffer_;  // kBufferBytes, aligned to kAlign in memory
  // The run of contiguous bytes taken, [head_, end_) in the file, at buffer_ + (offset - start_).
  std::uint64_t start_ = 0;  // aligned down from head_
  std::uint64_t head_ = 0;
  std::uint64_t end_ = 0;
};

}  // namespace facemote
