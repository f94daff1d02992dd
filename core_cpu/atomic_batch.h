#pragma once
// Atomic file writes in batches: the guarantees of writeFileAtomic (a reader sees the old file or
// the whole new one, and a file is durable before anyone is told it exists) for one flush a batch
// instead of two a file (an fsync of the file and one of its directory).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace facemote {

// Move-only. A file added is complete in a temporary beside its target ("." name ".tmp-PID-N");
// commit() makes every temporary durable (one syncfs of their filesystem), renames each over its
// target and syncs each target directory once. Temporaries never committed are removed when the
// batch is destroyed or discarded.
class AtomicBatch {
 public:
  AtomicBatch() = default;
  ~AtomicBatch();
  AtomicBatch(AtomicBatch&&) noexcept = default;
  AtomicBatch& operator=(AtomicBatch&&) = delete;
  AtomicBatch(const AtomicBatch&) = delete;
  AtomicBatch& operator=(const AtomicBatch&) = delete;

  // Writes `content` to a temporary for `path`; throws std::runtime_error naming the path and
  // the step that failed (nothing of this file is left then).
  void add(const std::string& path, std::string_view content);
  // Files added since the last commit.
  std::size_t pending() const { return pending_.size(); }
  // Makes every pending file durable and puts it in place, in the order added. Throws
  // std::runtime_error naming the step that failed: the files renamed before it stay (durable,
  // their directories synced), landed() says how many, and the rest are removed.
  void commit();
  // How many files the last commit put in place.
  std::size_t landed() const { return landed_; }
  // Removes the pending temporaries.
  void discard() noexcept;

 private:
  struct Pending {
    std::filesystem::path temporary;
    std::filesystem::path target;
  };
  std::vector<Pending> pending_;
  std::size_t landed_ = 0;
};

}  // namespace facemote
