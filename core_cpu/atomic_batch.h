#pragma once
// Atomic file writes in batches: the guarantees of writeFileAtomic (a reader sees the old file or
// the whole new one, and a file is durable before anyone is told it exists) for one flush a batch
// instead of two a file (an fsync of the file and one of its directory).
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core_cpu/directory.h"

namespace facemote {

// Move-only. Every file lands below `root`, by a relative path ("beg/x.fap") resolved from root's
// descriptor without following links (Directory::sub), so no link inside root can send a file
// out of it. A file added is complete in a temporary beside its target ("." name ".tmp-PID-N");
// commit() makes every temporary durable (one syncfs of their filesystem), renames each over its
// target and syncs each target directory once. Temporaries never committed are removed when the
// batch is destroyed or discarded.
class AtomicBatch {
 public:
  // `root` must outlive the batch.
  explicit AtomicBatch(const Directory& root) : root_(root) {}
  ~AtomicBatch();
  AtomicBatch(AtomicBatch&&) noexcept = default;
  AtomicBatch& operator=(AtomicBatch&&) = delete;
  AtomicBatch(const AtomicBatch&) = delete;
  AtomicBatch& operator=(const AtomicBatch&) = delete;

  // Writes `content` to a temporary for `relative` (its directory must exist); throws IoError
  // naming the path and the step that failed, or InputError for a link or a file on the way
  // (nothing of this file is left then).
  void add(const std::string& relative, std::string_view content);
  // Files added since the last commit.
  std::size_t pending() const { return pending_.size(); }
  // Makes every pending file durable and puts it in place, in the order added. Throws IoError
  // naming the step that failed: the files renamed before it stay (durable, their directories
  // synced), landed() says how many, and the rest are removed.
  void commit();
  // How many files the last commit put in place.
  std::size_t landed() const { return landed_.size(); }
  // Removes the files the last commit put in place, for a caller that could not record them
  // (a file of the same name they replaced is gone too). Best effort; never throws.
  void removeLanded() noexcept;
  // Removes the pending temporaries.
  void discard() noexcept;

 private:
  struct Pending {
    const Directory* dir;   // in dirs_
    std::string temporary;  // names in dir
    std::string target;
  };
  const Directory& directoryOf(const std::string& relative);

  const Directory& root_;
  std::map<std::string, Directory> dirs_;  // the target directories, opened below root_
  std::vector<Pending> pending_;
  std::vector<Pending> landed_;
};

}  // namespace facemote
