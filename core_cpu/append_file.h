#pragma once
// A file that grows by whole appends, for records that must never be half-written (the sweep's
// manifest): each append lands entirely or, on any failure, not at all.
#include <cstdint>
#include <string>
#include <string_view>

#include "core_cpu/directory.h"

namespace facemote {

// Move-only.
class AppendFile {
 public:
  // Creates `name` in `dir`, exclusively: never an existing file, never through a link. Throws
  // IoError (EEXIST when the name exists).
  static AppendFile create(const Directory& dir, const std::string& name);
  // Opens the existing regular file `name` in `dir` (never through a link) to append after its
  // content (a resumed run's manifest). Throws IoError, or InputError for a link or a file that
  // is not regular.
  static AppendFile openExisting(const Directory& dir, const std::string& name);
  // Releases what was reserved and not written.
  ~AppendFile();
  AppendFile(AppendFile&&) noexcept = default;
  AppendFile& operator=(AppendFile&&) = delete;

  // Sets aside space for `bytes` more beyond what is written and reserved, so that appends of
  // that much later find it even when the disk has filled meanwhile (fallocate, keeping the
  // size; where the file system cannot, it does nothing and appends may fail for want of
  // space). Reserving within the block the last reservation ended in makes no system call.
  // Throws IoError (ENOSPC when the disk is full); nothing changes then.
  void reserve(std::size_t bytes);
  // Writes `text` at the end, in one write. On a failure (a full disk, an I/O error, a short
  // write) the file is cut back to its size before, and IoError is thrown.
  void append(std::string_view text);
  // Bytes written.
  std::uint64_t size() const { return size_; }
  // The path it was created as, for messages.
  const std::string& path() const { return path_; }

 private:
  AppendFile(UniqueFd fd, std::string path) : fd_(std::move(fd)), path_(std::move(path)) {}
  UniqueFd fd_;
  std::string path_;
  std::uint64_t size_ = 0;
  std::uint64_t reserved_ = 0;      // beyond size_
  std::uint64_t allocatedEnd_ = 0;  // where the space fallocate set aside ends (0: none known)
  static constexpr std::uint64_t kBlockBytes = 4096;  // the page, and the usual block
  bool canReserve_ = true;
};

}  // namespace facemote
