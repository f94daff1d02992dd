#pragma once
// Unnamed temporary files (Linux's O_TMPFILE): written in a directory without any name there,
// named (linked) once they are durable. A batch's temporaries then cost the directory one entry
// each (the link) instead of three operations (a temporary's entry, its rename over the target,
// the removal of the old entry), and a crash leaves nothing behind: an unnamed file the process
// did not link is freed by the file system (docs/sweep.md, "Faults").
#include <string>

#include "core_cpu/directory.h"

namespace facemote {

// Move-only: an open unnamed file, closed (and so gone, unless linked) when destroyed.
class UnnamedFile {
 public:
  UnnamedFile() = default;
  ~UnnamedFile();
  UnnamedFile(UnnamedFile&& other) noexcept = default;
  UnnamedFile& operator=(UnnamedFile&& other) noexcept;

  // A new unnamed file in `dir`, or an empty one (!valid()) where unnamed files cannot be used:
  // the file system or kernel has none, /proc/self/fd cannot name one (linking goes through it),
  // or they would hold more than half the process's descriptor limit (each stays open until it
  // lands); the caller then writes a named temporary. Throws IoError naming `target` (the file
  // it is for) for any other failure, a full disk among them.
  static UnnamedFile open(const Directory& dir, const std::string& target);

  bool valid() const { return fd_.get() >= 0; }
  int fd() const { return fd_.get(); }
  // Gives the file the name `name` in `dir`, which must be the directory it was opened in; never
  // replaces anything there (EEXIST when the name is taken, a link included). Returns 0 or the
  // errno.
  int link(const Directory& dir, const std::string& name) const;
  // Closes it; an unlinked file is gone.
  void close();

 private:
  explicit UnnamedFile(UniqueFd fd) : fd_(std::move(fd)) {}
  UniqueFd fd_;
};

}  // namespace facemote
