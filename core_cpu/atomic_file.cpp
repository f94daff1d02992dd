// writeFileAtomic: temporary file in the target's directory, fsync, rename over the target.
// AtomicBatch: the same for many files, made durable together.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <set>
#include <utility>

#include "core_cpu/atomic_batch.h"
#include "core_cpu/direct_stream.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/output_guard.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

// ".NAME.tmp-PID-N" beside the target: same filesystem, so rename is atomic; unique per process
// and call, so concurrent writers never share a temporary.
std::string temporaryNameFor(const std::string& target) {
  static std::atomic<unsigned> counter{0};
  return "." + target + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// A temporary this large (and below 16 MiB, which writeContent sends to the disk itself) starts
// its writeback once written, not waiting for it: a batch of long outputs otherwise reaches the
// disk only at the batch's syncfs, after the run has computed them all. Small ones wait for the
// syncfs, one flush for many.
constexpr std::size_t kWritebackBytes = std::size_t{1} << 20;

void startWritebackIfLarge(int fd, std::size_t bytes) {
#if defined(__linux__)
  if (bytes >= kWritebackBytes) ::sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);  // best effort
#endif
}

// A temporary of two slices or more goes to the disk through O_DIRECT where the file system
// takes it (core_cpu/direct_stream.h), leaving the page cache alone; elsewhere a slice at a time:
// each slice's writeback starts once it is written, and the slice before it is waited for and
// dropped from the page cache, so the next slices reuse its pages rather than take memory not
// touched yet (W2's outputs are 25 MB each; docs/performance.md, "The page cache kept small").
constexpr std::size_t kSliceBytes = std::size_t{8} << 20;

#if defined(__linux__)
int writeSlices(int fd, std::string_view content) {
  for (std::size_t at = 0; at < content.size(); at += kSliceBytes) {
    const std::string_view slice = content.substr(at, kSliceBytes);
    if (const int err = writeAll(fd, slice); err != 0) return err;
    const auto offset = static_cast<off_t>(at);
    if (::sync_file_range(fd, offset, static_cast<off_t>(slice.size()), SYNC_FILE_RANGE_WRITE) != 0)
      return errno;
    if (at == 0) continue;
    const off_t before = offset - static_cast<off_t>(kSliceBytes);
    constexpr unsigned kWait =
        SYNC_FILE_RANGE_WAIT_BEFORE | SYNC_FILE_RANGE_WRITE | SYNC_FILE_RANGE_WAIT_AFTER;
    if (::sync_file_range(fd, before, static_cast<off_t>(kSliceBytes), kWait) != 0) return errno;
    ::posix_fadvise(fd, before, static_cast<off_t>(kSliceBytes), POSIX_FADV_DONTNEED);
  }
  return 0;
}

int writeDirect(DirectStream& stream, std::string_view content) {
  try {
    stream.write(0, content);
    stream.flush();
    return 0;
  } catch (const IoError& e) {
    return e.err();
  }
}
#endif

// Writes `content` at fd's offset (a new, empty temporary); returns 0 or the errno.
int writeContent(int fd, std::string_view content) {
#if defined(__linux__)
  if (content.size() >= 2 * kSliceBytes) {
    DirectStream stream(fd, "");
    return stream.direct() ? writeDirect(stream, content) : writeSlices(fd, content);
  }
#endif
  if (const int err = writeAll(fd, content); err != 0) return err;
  startWritebackIfLarge(fd, content.size());
  return 0;
}

// Writes `content` to a new temporary beside `name` in `dir` (fsynced when `sync`) and returns
// its name; on a failure removes it and throws IoError naming the target and the step.
std::string writeTemporary(const Directory& dir, const std::string& name, std::string_view content,
                           bool sync) {
  const std::string tmp = temporaryNameFor(name);
  // O_EXCL: a new file, never an existing one or the target of a link.
  UniqueFd fd(::openat(dir.fd(), tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
  if (fd.get() < 0) {
    const int err = errno;
    throw IoError(dir.pathOf(name), "cannot create temporary file " + dir.pathOf(tmp), err);
  }
  std::string step = "cannot write temporary file";
  int err = writeContent(fd.get(), content);
  if (err == 0 && sync && ::fsync(fd.get()) != 0) {
    err = errno;
    step = "cannot fsync temporary file";
  }
  if (const int closeErr = fd.close(); closeErr != 0 && err == 0) {
    err = closeErr;
    step = "cannot close temporary file";
  }
  if (err != 0) {
    ::unlinkat(dir.fd(), tmp.c_str(), 0);
    throw IoError(dir.pathOf(name), step, err);
  }
  return tmp;
}

// Writes back every dirty page of each filesystem the `dirs` are on (syncfs: one flush each);
// returns 0 or the errno.
int syncFilesystems(const std::set<const Directory*>& dirs) {
  std::set<dev_t> done;
  for (const Directory* dir : dirs) {
    struct stat st {};
    if (::fstat(dir->fd(), &st) != 0) return errno;
    if (done.insert(st.st_dev).second && ::syncfs(dir->fd()) != 0) return errno;
  }
  return 0;
}

// The directory `parent` that `path` goes in; throws IoError naming `path`.
Directory openDirectoryOf(const std::string& path, const std::string& parent) {
  try {
    return Directory::open(parent);
  } catch (const IoError& e) {
    throw IoError(path, "cannot open its directory " + (parent.empty() ? "." : parent), e.err());
  }
}

}  // namespace

void writeFileAtomic(const std::string& path, std::string_view content) {
  const fs::path target(path);
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw InputError(path, 0, "expected a file name");
  }
  const std::string parent = target.parent_path().string();
  const Directory dir = openDirectoryOf(path, parent);
  struct stat st {};
  if (::fstatat(dir.fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0) {
    if (const std::string why = unreplaceableReason(st.st_mode); !why.empty()) {
      throw InputError(path, 0, why);
    }
  }
  const std::string tmp = writeTemporary(dir, name, content, true);
  if (::renameat(dir.fd(), tmp.c_str(), dir.fd(), name.c_str()) != 0) {
    const int err = errno;
    ::unlinkat(dir.fd(), tmp.c_str(), 0);
    throw IoError(path, "cannot rename temporary file over it", err);
  }
  dir.sync();  // makes the rename durable; best effort: the new content is already in place
}

AtomicBatch::~AtomicBatch() {
  discard();
}

AtomicBatch::Temporary::~Temporary() {
  if (file_.dir && !file_.temporary.empty()) {
    ::unlinkat(file_.dir->fd(), file_.temporary.c_str(), 0);
  }
}

std::shared_ptr<const Directory> AtomicBatch::directoryOf(const std::string& relative) {
  const std::lock_guard lock(dirsMutex_);
  auto found = dirs_.find(relative);
  if (found == dirs_.end()) {
    auto dir = std::make_shared<const Directory>(root_.sub(relative, false));
    found = dirs_.emplace(relative, std::move(dir)).first;
  }
  return found->second;
}

AtomicBatch::Temporary AtomicBatch::write(const std::string& relative, std::string_view content) {
  const fs::path path(relative);
  const std::string name = path.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw InputError(root_.pathOf(relative), 0, "expected a file name");
  }
  std::shared_ptr<const Directory> dir = directoryOf(path.parent_path().string());
  UnnamedFile unnamed;
  if (temporaries_ == Temporaries::kUnnamedWherePossible) unnamed = UnnamedFile::open(*dir, name);
  if (!unnamed.valid()) {
    std::string tmp = writeTemporary(*dir, name, content, false);  // the commit syncs the batch
    return Temporary({std::move(dir), std::move(tmp), {}, name});
  }
  if (const int err = writeContent(unnamed.fd(), content); err != 0) {
    throw IoError(dir->pathOf(name), "cannot write temporary file", err);  // closed: gone
  }
  return Temporary({std::move(dir), {}, std::move(unnamed), name});
}

int AtomicBatch::land(Pending& file, std::string& step) {
  const Directory& dir = *file.dir;
  if (file.unnamed.valid()) {
    step = "cannot link temporary file as it";
    int err = file.unnamed.link(dir, file.target);
    if (err == EEXIST) {  // replaced as a named temporary would replace it: a rename over it
      std::string temporary = temporaryNameFor(file.target);
      err = file.unnamed.link(dir, temporary);
      if (err == 0) file.temporary = std::move(temporary);
    }
    file.unnamed.close();
    if (err != 0 || file.temporary.empty()) return err;
  }
  step = "cannot rename temporary file over it";
  if (::renameat(dir.fd(), file.temporary.c_str(), dir.fd(), file.target.c_str()) != 0) {
    const int err = errno;
    ::unlinkat(dir.fd(), file.temporary.c_str(), 0);
    return err;
  }
  return 0;
}

void AtomicBatch::add(Temporary file) {
  if (pending_.empty()) {  // a new batch: the last one's directories are done with
    landed_.clear();
    const std::lock_guard lock(dirsMutex_);
    dirs_.clear();
  }
  pending_.push_back(std::exchange(file.file_, {}));
}

void AtomicBatch::commit() {
  landed_.clear();
  if (pending_.empty()) return;
  std::set<const Directory*> dirs;
  for (const Pending& p : pending_) dirs.insert(p.dir.get());
  if (const int err = syncFilesystems(dirs); err != 0) {
    const std::string first = pending_.front().dir->pathOf(pending_.front().target);
    discard();
    throw IoError(first, "cannot sync the batch of " + std::to_string(dirs.size()) + " directories",
                  err);
  }
  for (Pending& p : pending_) {
    std::string step;
    if (const int err = land(p, step); err != 0) {
      const std::string target = p.dir->pathOf(p.target);
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(landed()));
      discard();
      for (const Directory* dir : dirs) dir->sync();  // the links and renames that were made
      throw IoError(target, step, err);
    }
    landed_.push_back(std::move(p));
  }
  pending_.clear();
  for (const Directory* dir : dirs) dir->sync();  // makes the renames durable
}

void AtomicBatch::removeLanded() noexcept {
  std::set<const Directory*> dirs;
  for (const Pending& p : landed_) {
    ::unlinkat(p.dir->fd(), p.target.c_str(), 0);
    dirs.insert(p.dir.get());
  }
  for (const Directory* dir : dirs) dir->sync();
  landed_.clear();
}

void AtomicBatch::discard() noexcept {
  for (const Pending& p : pending_) {
    if (!p.temporary.empty()) ::unlinkat(p.dir->fd(), p.temporary.c_str(), 0);
  }
  pending_.clear();  // closes the unnamed ones: gone
}

}  // namespace facemote
