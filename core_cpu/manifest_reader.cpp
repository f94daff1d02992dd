#include "core_cpu/manifest_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

#include "core_cpu/content_hash.h"
#include "core_cpu/error.h"
#include "core_cpu/json_file.h"

namespace facemote {
namespace {

// A path that names a file below DIR: relative, no empty, "." or ".." component, no NUL.
bool staysInside(const std::string& path) {
  if (path.empty() || path.front() == '/' || path.find('\0') != std::string::npos) return false;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = std::min(path.find('/', start), path.size());
    const std::string_view part(path.data() + start, slash - start);
    if (part.empty() || part == "." || part == "..") return false;
    start = slash + 1;
  }
  return true;
}

bool isHash(const std::string& text) {
  constexpr std::string_view kPrefix = "xxh3-128:";
  if (text.size() != kPrefix.size() + 32 || text.compare(0, kPrefix.size(), kPrefix) != 0) {
    return false;
  }
  return text.find_first_not_of("0123456789abcdef", kPrefix.size()) == std::string::npos;
}

UniqueFd openRegular(const Directory& dir, const std::string& name) {
  UniqueFd fd(::openat(dir.fd(), name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  struct stat st {};
  if (fd.get() >= 0 && (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode))) return UniqueFd();
  return fd;
}

}  // namespace

ManifestReader::ManifestReader(const Directory& dir, const std::string& name)
    : path_(dir.pathOf(name)) {
  fd_ = UniqueFd(::openat(dir.fd(), name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (fd_.get() < 0) {
    const int err = errno;
    if (err == ELOOP) throw InputError(path_, 0, "is a symbolic link; refusing to read it");
    throw IoError(path_, "cannot open", err);
  }
  struct stat st {};
  if (::fstat(fd_.get(), &st) != 0 || !S_ISREG(st.st_mode)) {
    throw InputError(path_, 0, "is not a regular file");
  }
}

bool ManifestReader::nextLine(std::string& line) {
  for (;;) {
    const std::size_t newline = buffer_.find('\n', start_);
    if (newline != std::string::npos) {
      if (newline - start_ >= kMaxManifestLine) break;
      line.assign(buffer_, start_, newline + 1 - start_);
      start_ = newline + 1;
      ++number_;
      return true;
    }
    if (buffer_.size() - start_ >= kMaxManifestLine) break;
    if (eof_) {
      droppedTail_ = start_ < buffer_.size();
      return false;
    }
    buffer_.erase(0, start_);
    start_ = 0;
    char chunk[65536];
    const ssize_t n = ::read(fd_.get(), chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw IoError(path_, "cannot read", errno);
    eof_ = n == 0;
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
  throw InputError(path_, static_cast<int>(number_ + 1),
                   "line longer than " + std::to_string(kMaxManifestLine) + " bytes");
}

bool ManifestReader::next(ManifestRecord& record, std::size_t jobs) {
  if (!nextLine(record.line)) return false;
  record.number = number_;
  const int lineNo = static_cast<int>(number_);
  nlohmann::json value;
  try {
    value = parseJson(record.line, path_ + ":" + std::to_string(lineNo));
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (expected one JSON object a line)");
  }
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!value.is_object() || !value.contains(key)) {
      throw InputError(path_, lineNo, std::string("expected a JSON object with \"") + key + "\"");
    }
    return value[key];
  };
  const nlohmann::json& job = field("job");
  if (!job.is_number_unsigned() || job.get<std::uint64_t>() >= jobs) {
    throw InputError(path_, lineNo,
                     "\"job\" must be an integer from 0 to " + std::to_string(jobs - 1) +
                         " (the run's jobs), found " + excerpt(job));
  }
  const nlohmann::json& output = field("output");
  if (!output.is_string() || !staysInside(output.get<std::string>())) {
    throw InputError(path_, lineNo, "\"output\" must be a relative path inside the directory");
  }
  const nlohmann::json& hash = field("hash");
  if (!hash.is_string() || !isHash(hash.get<std::string>())) {
    throw InputError(path_, lineNo, "\"hash\" must be \"xxh3-128:\" and 32 hex digits");
  }
  record.job = job.get<std::size_t>();
  record.output = output.get<std::string>();
  record.hash = hash.get<std::string>();
  return true;
}

bool outputMatches(const Directory& root, const std::string& relative, const std::string& hash) {
  const std::filesystem::path path(relative);
  UniqueFd fd;
  try {
    fd = openRegular(root.sub(path.parent_path().string(), false), path.filename().string());
  } catch (const std::exception&) {
    return false;  // a link or a missing directory on the way
  }
  if (fd.get() < 0) return false;
  ContentHasher hasher;
  char chunk[65536];
  for (;;) {
    const ssize_t n = ::read(fd.get(), chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) break;
    hasher.update({chunk, static_cast<std::size_t>(n)});
  }
  return hasher.hash() == hash;
}

ReplacementFile::ReplacementFile(const Directory& root, const std::string& name)
    : root_(root),
      name_(name),
      temporary_("." + name + ".tmp-" + std::to_string(::getpid()) + "-new") {
  ::unlinkat(root.fd(), temporary_.c_str(), 0);  // left by a kill of an earlier try
  fd_ = UniqueFd(::openat(root.fd(), temporary_.c_str(),
                          O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666));
  if (fd_.get() < 0) throw IoError(root.pathOf(temporary_), "cannot create", errno);
}

ReplacementFile::~ReplacementFile() {
  if (fd_.get() >= 0) ::unlinkat(root_.fd(), temporary_.c_str(), 0);
}

void ReplacementFile::add(std::string_view text) {
  pending_ += text;
  if (pending_.size() >= (1u << 20)) flush();
}

void ReplacementFile::commit() {
  flush();
  if (::fsync(fd_.get()) != 0) throw IoError(root_.pathOf(temporary_), "cannot fsync", errno);
  fd_.close();
  if (::renameat(root_.fd(), temporary_.c_str(), root_.fd(), name_.c_str()) != 0) {
    const int err = errno;
    ::unlinkat(root_.fd(), temporary_.c_str(), 0);
    throw IoError(root_.pathOf(name_), "cannot rename the new file over it", err);
  }
  root_.sync();
}

void ReplacementFile::flush() {
  if (const int err = writeAll(fd_.get(), pending_); err != 0) {
    throw IoError(root_.pathOf(temporary_), "cannot write", err);
  }
  pending_.clear();
}

}  // namespace facemote
