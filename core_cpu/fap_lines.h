#pragma once
// The lines of a FAP text, in memory or read from a file through a bounded buffer, so reading
// takes the clip's memory and never the file's (docs/fap-format.md, Limits). For fap_read.cpp.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote::fap_text {

// The whitespace between fields (not '\n', which ends a line).
inline bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// `s` without leading and trailing whitespace.
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

// "0x1b".
std::string hexByte(unsigned char c);

// One line without its terminator, with its 1-based number. The text stays valid until the
// cursor that gave it moves on.
struct Line {
  std::string_view text;
  int number = 0;
};

// A regular file opened for reading; refuses anything else (a FIFO would block, a directory
// cannot be read) and files over kMaxFapFileBytes, before reading them.
class FapFile {
 public:
  explicit FapFile(const std::string& path);
  ~FapFile();
  FapFile(const FapFile&) = delete;
  FapFile& operator=(const FapFile&) = delete;

  // The size when opened.
  std::int64_t size() const { return size_; }
  // Reads up to `room` bytes into `out`; 0 at the end. Throws InputError on a read error, or
  // when the file grew past kMaxFapFileBytes while read.
  std::size_t read(char* out, std::size_t room);

 private:
  const std::string& path_;
  int fd_ = -1;
  std::int64_t size_ = 0;
  std::int64_t read_ = 0;
};

// Walks a text line by line, skipping blank and '#' lines and noting line endings and comments
// in `dialect`. Skips a UTF-8 byte-order mark at the very start; refuses one anywhere else, any
// control byte, and a line over kMaxFapLineBytes (its "\r\n" or "\n" not counted), naming the
// line.
class LineCursor {
 public:
  // Lines of `text`, all in memory.
  LineCursor(std::string_view text, const std::string& source, Dialect& dialect);
  // Lines of `file`, read through a buffer of kMaxFapLineBytes + 64 KiB.
  LineCursor(FapFile& file, const std::string& source, Dialect& dialect);

  // The next line that is neither blank nor a comment; nullopt at the end of the text.
  std::optional<Line> nextContent();
  // Number of the last line taken (the last line of the file once nextContent() ran out; 0 when
  // the text was empty).
  int lastLine() const { return number_; }

 private:
  std::optional<Line> take();
  std::optional<std::string_view> nextRaw();
  bool refill();
  void skipByteOrderMark();
  void requireText(const Line& line) const;
  void requireLength(std::string_view raw) const;

  FapFile* file_ = nullptr;
  const std::string& source_;
  Dialect& dialect_;
  std::vector<char> buffer_;  // reading a file: holds window_
  std::string_view window_;   // the text not yet taken (in memory: all of it)
  std::size_t scanned_ = 0;   // bytes of window_ known to hold no '\n'
  bool started_ = false;      // the byte-order mark has been looked for
  bool terminated_ = false;   // the last line taken ended in '\n'
  int number_ = 0;
};

}  // namespace facemote::fap_text
