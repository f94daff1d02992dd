#pragma once
// Reading a run's manifest back (resume, finish) as hostile input: bounded lines, each a JSON
// object whose job, output and hash are checked, errors naming the file and the line.
#include <cstddef>
#include <string>
#include <string_view>

#include "core_cpu/directory.h"

namespace facemote {

// The longest manifest line read back (a line holds two paths of at most 4096 bytes each).
inline constexpr std::size_t kMaxManifestLine = 16 * 1024;

// One line of a manifest.
struct ManifestRecord {
  std::size_t job = 0;
  std::string output;  // relative to DIR, checked to stay inside it
  std::string hash;    // "xxh3-128:" and 32 hex digits
  std::string line;    // the whole line, with its newline
  std::size_t number = 0;
};

// Streams the lines of `name` in `dir` (opened without following links). A last line without
// its newline (a kill during the manifest's write, docs/sweep.md "Faults") is dropped, and
// droppedTail() says so.
class ManifestReader {
 public:
  // Throws InputError when the file is a link or not a regular file, IoError when it cannot be
  // opened (ENOENT when it does not exist).
  ManifestReader(const Directory& dir, const std::string& name);
  // The next line; false at the end. Throws InputError("FILE:LINE: ...") for a line longer than
  // kMaxManifestLine, one that is not a JSON object, or a job that is not an integer below
  // `jobs`, an output that is not a relative path inside DIR, or a hash of the wrong form.
  bool next(ManifestRecord& record, std::size_t jobs);
  bool droppedTail() const { return droppedTail_; }
  const std::string& path() const { return path_; }

 private:
  bool nextLine(std::string& line);
  UniqueFd fd_;
  std::string path_;
  std::string buffer_;
  std::size_t start_ = 0;  // of the unread part of buffer_
  bool eof_ = false;
  bool droppedTail_ = false;
  std::size_t number_ = 0;
};

// Whether `relative` below `root` is a regular file (reached without following links) whose
// content hash is `hash`. Missing, a link, or another hash: false.
bool outputMatches(const Directory& root, const std::string& relative, const std::string& hash);

// A file that replaces `name` in `root` once complete: written to a temporary beside it
// (".NAME.tmp-PID-new", a temporary as resumeRun knows them), then fsynced and renamed over it by
// commit(); removed if never committed.
class ReplacementFile {
 public:
  ReplacementFile(const Directory& root, const std::string& name);
  ~ReplacementFile();
  ReplacementFile(const ReplacementFile&) = delete;
  ReplacementFile& operator=(const ReplacementFile&) = delete;
  void add(std::string_view text);
  void commit();

 private:
  void flush();
  const Directory& root_;
  std::string name_;
  std::string temporary_;
  UniqueFd fd_;
  std::string pending_;
};

}  // namespace facemote
