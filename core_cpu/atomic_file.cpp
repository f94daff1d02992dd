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
  int err = writeAll(fd.get(), content);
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
  if (file_.dir) ::unlinkat(file_.dir->fd(), file_.temporary.c_str(), 0);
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
  std::string tmp = writeTemporary(*dir, name, content, false);  // the commit syncs the batch
  return Temporary({std::move(dir), std::move(tmp), name});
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
    if (::renameat(p.dir->fd(), p.temporary.c_str(), p.dir->fd(), p.target.c_str()) != 0) {
      const int err = errno;
      const std::string target = p.dir->pathOf(p.target);
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(landed()));
      discard();
      for (const Directory* dir : dirs) dir->sync();  // the renames that were made
      throw IoError(target, "cannot rename temporary file over it", err);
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
  for (const Pending& p : pending_) ::unlinkat(p.dir->fd(), p.temporary.c_str(), 0);
  pending_.clear();
}

}  // namespace facemote
