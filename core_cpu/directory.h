#pragma once
// Directories that outputs are created in by name, never through a link: the directory's
// descriptor is held, and every name below it is resolved from that descriptor, one component at
// a time, without following symbolic links (docs/sweep.md, "Links and special files").
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace facemote {

// Move-only owner of one file descriptor; -1 is none.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd();
  UniqueFd(UniqueFd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  // Closes the descriptor; returns 0 or the errno of close.
  int close();

 private:
  int fd_ = -1;
};

// A failed system call on a file: "PATH: WHAT: <the system's reason>", and the errno, so a
// caller can tell a full disk from other failures.
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& path, const std::string& what, int err);
  // A new error saying `before` happened first, then this one; this one's errno.
  IoError after(const std::exception& before) const;
  int err() const { return err_; }
  // No space left on the file system, or the user's quota on it is spent.
  bool diskFull() const;

 private:
  IoError(const std::string& text, int err) : std::runtime_error(text), err_(err) {}
  int err_;
};

// Whether `e` is an IoError for a full disk.
bool isDiskFull(const std::exception& e);

// Writes all of `content` to `fd` (at `offset`, or at its file position when offset < 0),
// retrying short writes and EINTR; returns 0 or the errno.
int writeAll(int fd, std::string_view content, long long offset = -1);

// An open directory. Move-only.
class Directory {
 public:
  // Opens `path` as given (links in it are followed: the caller named it); "" is the current
  // directory. Throws IoError.
  static Directory open(const std::string& path);
  // The subdirectory at `relative` ("a" or "a/b"), each component opened without following
  // links; with `create`, missing components are made first. Throws InputError naming a
  // component that is a symbolic link or not a directory, IoError otherwise.
  Directory sub(std::string_view relative, bool create) const;

  int fd() const { return fd_.get(); }
  // The path it was opened as, for messages.
  const std::string& path() const { return path_; }
  // path() + "/" + name, for messages.
  std::string pathOf(std::string_view name) const;
  // fsync of the directory itself (makes the renames in it durable); returns 0 or the errno.
  int sync() const;

 private:
  Directory(UniqueFd fd, std::string path) : fd_(std::move(fd)), path_(std::move(path)) {}
  UniqueFd fd_;
  std::string path_;
};

}  // namespace facemote
