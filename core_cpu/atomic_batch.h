#pragma once
// Atomic file writes in batches: the guarantees of writeFileAtomic (a reader sees the old file or
// the whole new one, and a file is durable before anyone is told it exists) for one flush a batch
// instead of two a file (an fsync of the file and one of its directory).
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "core_cpu/directory.h"
#include "core_cpu/unnamed_file.h"

namespace facemote {

// Move-only. Every file lands below `root`, by a relative path ("beg/x.fap") resolved from root's
// descriptor without following links (Directory::sub), so no link inside root can send a file
// out of it. A file added is complete in a temporary in its target's directory: an unnamed one
// (UnnamedFile, core_cpu/unnamed_file.h) where the system allows, else one named beside its
// target ("." name ".tmp-PID-N"). commit() makes every temporary durable (one syncfs of their
// filesystem), then links each unnamed one under its target's name (or, when that name is taken,
// under a temporary name renamed over it) and renames each named one over its target, and syncs
// each target directory once. Temporaries never committed are removed when the batch is
// destroyed or discarded (an unnamed one is gone once closed, even after a crash).
//
// Writing a temporary (write()) is thread-safe, so many threads can write files while one
// thread adds them to the batch in the order it wants them landed and commits.
class AtomicBatch {
 public:
  // How temporaries are made: unnamed where the system allows (the default), or always named.
  enum class Temporaries { kUnnamedWherePossible, kNamed };

 private:
  struct Pending {
    std::shared_ptr<const Directory> dir;  // kept open while any of its files is pending
    std::string temporary;                 // its name in dir; empty for an unnamed one
    UnnamedFile unnamed;                   // an unnamed one, open until it lands
    std::string target;
  };

 public:
  // A file complete in its temporary, not yet in the batch; the temporary is removed if it is
  // destroyed before add() takes it.
  class Temporary {
   public:
    Temporary(Temporary&&) noexcept = default;
    Temporary& operator=(Temporary&&) = delete;
    ~Temporary();

   private:
    friend class AtomicBatch;
    explicit Temporary(Pending file) : file_(std::move(file)) {}
    Pending file_;  // dir is null once moved from or added
  };

  // `root` must outlive the batch and every Temporary it wrote.
  explicit AtomicBatch(const Directory& root,
                       Temporaries temporaries = Temporaries::kUnnamedWherePossible)
      : root_(root), temporaries_(temporaries) {}
  ~AtomicBatch();
  AtomicBatch(const AtomicBatch&) = delete;
  AtomicBatch& operator=(const AtomicBatch&) = delete;

  // Writes `content` to a temporary for `relative` (its directory must exist); throws IoError
  // naming the path and the step that failed, or InputError for a link or a file on the way
  // (nothing of this file is left then). Safe from many threads at once, and beside add() and
  // commit().
  Temporary write(const std::string& relative, std::string_view content);
  // Adds a file write() made to the batch; commit() lands files in the order added.
  void add(Temporary file);
  void add(const std::string& relative, std::string_view content) { add(write(relative, content)); }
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
  std::shared_ptr<const Directory> directoryOf(const std::string& relative);
  // Puts one temporary in place; returns 0 or the errno, and the step that failed in `step`.
  static int land(Pending& file, std::string& step);

  const Directory& root_;
  Temporaries temporaries_;
  std::mutex dirsMutex_;  // write() runs on many threads
  // The target directories of this batch, opened below root_.
  std::map<std::string, std::shared_ptr<const Directory>> dirs_;
  std::vector<Pending> pending_;
  std::vector<Pending> landed_;
};

}  // namespace facemote
