#pragma once
// One .npy array that several processes fill at once: the shards of a NumPy dataset, or a
// resumed run, in the dataset's staging directory (docs/datasets.md, "Resume and shards"). The
// array's layout is decided by the plan, so every process expects the same header and size; the
// first to need it creates it whole, and the others open it.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core_cpu/direct_stream.h"
#include "core_cpu/directory.h"
#include "core_cpu/npy_file.h"

namespace facemote {

// Move-only.
class SharedNpyFile {
 public:
  // What a creator writes into a new array before anyone else can see it.
  using Fill = std::function<void(SharedNpyFile& file)>;

  // Opens `name` in `dir` for reading and writing, never through a link, checking that its
  // header and size are exactly those of `dtype` and `shape`. When there is none, creates it: a
  // temporary (".NAME.tmp-PID-N") at its full size, header written, `fill` run (on this thread,
  // its writes through a DirectStream), fsynced, then linked to `name` unless another process
  // linked its own first (that one is opened then). So `name`, once it exists, is always whole.
  // Throws InputError for a link, another file or another array under `name`; std::runtime_error
  // (IoError) for an I/O failure.
  static SharedNpyFile openOrCreate(const Directory& dir, const std::string& name, NpyDtype dtype,
                                    std::vector<std::uint64_t> shape, const Fill& fill);
  // Opens `name` in `dir` read-only, never through a link, and reads its header (checking the
  // file's size). Throws InputError naming it.
  static SharedNpyFile openExisting(const Directory& dir, const std::string& name);

  // Writes `values` at element `offset` with pwrite; safe from many processes and threads for
  // disjoint slices. Throws std::logic_error for the wrong type or a slice past the end.
  template <class T>
  void write(std::uint64_t offset, std::span<const T> values) {
    writeElements(npyDtypeOf<T>(), offset, values.data(), values.size());
  }
  // A writer of this file's slices for one thread, with O_DIRECT where the file system takes it
  // (core_cpu/direct_stream.h), at the file offsets byteOffsetOf gives; valid while this is.
  DirectStream stream(DirectStream::Mode mode = DirectStream::defaultMode()) const {
    return DirectStream(fd_.get(), path_, mode);
  }
  // The file offset of element `offset`, checking that `count` elements fit there. Throws
  // std::logic_error past the end.
  std::uint64_t byteOffsetOf(std::uint64_t offset, std::uint64_t count) const;
  // Reads `count` elements at `offset` into `out` (`count * itemsize` bytes). Throws
  // std::logic_error past the end, IoError for a failed read.
  void readBytes(std::uint64_t offset, std::uint64_t count, char* out) const;
  // The content hash of `count` elements' bytes at `offset` (contentHash of what write() wrote).
  std::string hashOf(std::uint64_t offset, std::uint64_t count) const;
  // fdatasync: the slices written so far survive a crash. Throws IoError.
  void sync() const;
  // Starts writing the slices written so far to disk (Linux's sync_file_range; elsewhere
  // nothing), so that the disk writes while the run computes and sync() finds little left; first
  // waits for what the last call started, and drops those pages from the page cache. A failure
  // of that wait is thrown by the next sync(). Not concurrently with sync().
  void startWriteback() const;

  const std::string& path() const { return path_; }
  NpyDtype dtype() const { return dtype_; }
  const std::vector<std::uint64_t>& shape() const { return shape_; }
  std::uint64_t elementCount() const { return elements_; }

 private:
  SharedNpyFile(UniqueFd fd, std::string path, NpyDtype dtype, std::vector<std::uint64_t> shape);
  void checkRange(std::uint64_t offset, std::uint64_t count) const;
  void writeElements(NpyDtype type, std::uint64_t offset, const void* data, std::uint64_t count);
  // Runs a creator's `fill` with write() going through one DirectStream: an array laid out from
  // the plan is written once, in order (W2's inputs.npy is 435 MB), then flushed.
  void fillThroughStream(const Fill& fill);

  UniqueFd fd_;
  std::string path_;
  NpyDtype dtype_;
  std::vector<std::uint64_t> shape_;
  std::uint64_t elements_ = 0;
  std::uint64_t dataOffset_ = 0;
  mutable int writebackError_ = 0;   // the errno startWriteback's wait returned, for sync()
  DirectStream* filling_ = nullptr;  // while fillThroughStream runs
};

}  // namespace facemote
