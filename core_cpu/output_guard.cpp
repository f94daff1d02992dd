#include "core_cpu/output_guard.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <system_error>

#include "core_cpu/directory.h"
#include "core_cpu/errno_text.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

// The input that `file` is (the same device and inode, whatever its name), or nullptr.
const std::string* inputAt(const struct stat& file, std::span<const std::string> inputs) {
  for (const std::string& input : inputs) {
    struct stat st {};
    if (::stat(input.c_str(), &st) == 0 && st.st_dev == file.st_dev && st.st_ino == file.st_ino) {
      return &input;
    }
  }
  return nullptr;
}

void checkStandardOutput(std::span<const std::string> inputs) {
  struct stat st {};
  if (::fstat(STDOUT_FILENO, &st) != 0) return;  // closed: the write fails and says so
  if (const std::string* input = inputAt(st, inputs)) {
    throw InputError("standard output is the input " + *input + "; refusing to overwrite it");
  }
}

bool isInside(const fs::path& file, const fs::path& dir) {
  const auto [d, f] = std::mismatch(dir.begin(), dir.end(), file.begin(), file.end());
  return d == dir.end();
}

// A file name that is absent must be one in an existing directory.
void checkNewFile(const std::string& path) {
  const fs::path target(path);
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(path, 0, "expected a file name");
  const std::string parent = target.parent_path().string();
  struct stat st {};
  if (::stat(parent.empty() ? "." : parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw InputError(path, 0, "its directory " + parent + " does not exist");
  }
}

}  // namespace

std::string unreplaceableReason(unsigned mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISLNK(mode)) {
    return "is a symbolic link; facemote neither writes through a link nor replaces it (name the "
           "file it points at, or remove the link)";
  }
  if (S_ISDIR(mode)) return "is a directory; expected a file name";
  const char* kind = S_ISFIFO(mode) ? "a FIFO" : S_ISSOCK(mode) ? "a socket" : "a device";
  return std::string("is ") + kind + ", not a regular file; refusing to replace it";
}

void checkOutputFile(const std::string& path, std::span<const std::string> inputs) {
  if (path == kStandardOutput) return checkStandardOutput(inputs);
  if (path.empty()) throw InputError("the output is an empty path; expected a file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {  // follows links: a link to an input is that input
    if (const std::string* input = inputAt(st, inputs)) {
      throw InputError(path, 0, "is the input " + *input + "; refusing to overwrite it");
    }
  }
  if (::lstat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err != ENOENT) throw InputError(path, 0, "cannot be an output: " + errnoText(err));
    return checkNewFile(path);
  }
  if (const std::string why = unreplaceableReason(st.st_mode); !why.empty()) {
    throw InputError(path, 0, why);
  }
}

void checkOutputDirectory(const std::string& dir, std::span<const std::string> inputs,
                          std::span<const std::string> subdirs) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, 0, "exists and is not a directory");
  const fs::path root = fs::canonical(dir, ec);
  for (const std::string& input : inputs) {
    std::error_code inputEc;
    const fs::path file = fs::weakly_canonical(input, inputEc);
    if (!ec && !inputEc && isInside(file, root)) {
      throw InputError(input, 0, "is inside the output directory; refusing to write into it");
    }
  }
  for (const std::string& sub : subdirs) {
    const std::string path = (fs::path(dir) / sub).string();
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) continue;  // absent: it is created
    if (const std::string why = unusableDirectoryReason(st.st_mode); !why.empty()) {
      throw InputError(path, 0, why);
    }
  }
}

void checkOutputFilesIn(const std::string& dir, std::span<const std::string> names) {
  for (const std::string& name : names) {
    const std::string path = (fs::path(dir) / name).string();
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) continue;  // absent: it is created
    if (const std::string why = unreplaceableReason(st.st_mode); !why.empty()) {
      throw InputError(path, 0, why);
    }
  }
}

std::string unusableDirectoryReason(unsigned mode) {
  if (S_ISDIR(mode)) return "";
  if (S_ISLNK(mode)) return "is a symbolic link; refusing to write through it";
  return "exists and is not a directory";
}

void writeOutput(const std::string& path, std::string_view content) {
  if (path != kStandardOutput) return writeFileAtomic(path, content);
  if (const int err = writeAll(STDOUT_FILENO, content); err != 0) {
    throw IoError("standard output", "cannot write", err);
  }
}

}  // namespace facemote
