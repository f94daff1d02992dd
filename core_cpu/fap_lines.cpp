// The lines of a FAP text, in memory or read from a file through a bounded buffer.
#include "core_cpu/fap_lines.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core_cpu/errno_text.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"

namespace facemote::fap_text {
namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
constexpr std::size_t kReadBlockBytes = 64 * 1024;

InputError tooLarge(const std::string& path, const std::string& found) {
  return InputError(path, 0,
                    "expected a FAP file of at most " + std::to_string(kMaxFapFileBytes) +
                        " bytes, found " + found);
}

// The size of the file open as `fd`; refuses what is not a regular file and files over the
// limit.
std::int64_t regularFileSize(int fd, const std::string& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, 0, "cannot stat: " + errnoText(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, 0, "expected a regular file, found a directory");
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path, 0, "expected a regular file, found a device, FIFO or socket");
  }
  if (st.st_size > kMaxFapFileBytes) throw tooLarge(path, std::to_string(st.st_size) + " bytes");
  return st.st_size;
}

}  // namespace

std::string hexByte(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", c);
  return buf;
}

FapFile::FapFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, 0, "cannot open: " + errnoText(errno));
  try {
    size_ = regularFileSize(fd_, path);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

FapFile::~FapFile() {
  ::close(fd_);
}

std::size_t FapFile::read(char* out, std::size_t room) {
  for (;;) {
    const ssize_t n = ::read(fd_, out, room);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path_, 0, "cannot read: " + errnoText(errno));
    read_ += n;
    // The file may grow while it is read; the limit holds for what is actually read.
    if (read_ > kMaxFapFileBytes) throw tooLarge(path_, "more (it grew while read)");
    return static_cast<std::size_t>(n);
  }
}

LineCursor::LineCursor(std::string_view text, const std::string& source, Dialect& dialect)
    : source_(source), dialect_(dialect), window_(text) {}

LineCursor::LineCursor(FapFile& file, const std::string& source, Dialect& dialect)
    : file_(&file),
      source_(source),
      dialect_(dialect),
      buffer_(kMaxFapLineBytes + 2 + kReadBlockBytes) {}

std::optional<Line> LineCursor::nextContent() {
  while (std::optional<Line> line = take()) {
    std::string_view content = trim(line->text);
    if (content.empty()) continue;
    if (content.front() == '#') {
      dialect_.comments = true;
      continue;
    }
    return line;
  }
  return std::nullopt;
}

std::optional<Line> LineCursor::take() {
  std::optional<std::string_view> raw = nextRaw();
  if (!raw) return std::nullopt;
  Line line{*raw, ++number_};
  if (!line.text.empty() && line.text.back() == '\r') {
    dialect_.crlf = dialect_.crlf || terminated_;  // a lone '\r' ending the text is no CRLF
    line.text.remove_suffix(1);
  }
  requireText(line);
  return line;
}

// The bytes up to the next '\n' (or the end of the text); nullopt at the end. Looks at most
// kMaxFapLineBytes + 2 bytes ahead (a line, '\r', '\n'), so an endless line is refused having
// read only that much.
std::optional<std::string_view> LineCursor::nextRaw() {
  if (!started_) skipByteOrderMark();
  for (;;) {
    const std::string_view head = window_.substr(0, kMaxFapLineBytes + 2);
    const std::size_t end = head.find('\n', scanned_);
    if (end != std::string_view::npos) {
      const std::string_view raw = window_.substr(0, end);
      requireLength(raw);
      window_.remove_prefix(end + 1);
      scanned_ = 0;
      terminated_ = true;
      return raw;
    }
    if (head.size() > kMaxFapLineBytes + 1) requireLength(head);
    scanned_ = head.size();
    if (!refill()) break;
  }
  if (window_.empty()) return std::nullopt;
  requireLength(window_);
  const std::string_view raw = window_;
  window_ = {};
  scanned_ = 0;
  terminated_ = false;
  return raw;
}

// A line's bytes, a '\r' before its '\n' not counted, are at most kMaxFapLineBytes.
void LineCursor::requireLength(std::string_view raw) const {
  const std::size_t length = raw.size() - (raw.ends_with('\r') ? 1 : 0);
  if (length > kMaxFapLineBytes) {
    throw InputError(source_, number_ + 1,
                     "expected a line of at most " + std::to_string(kMaxFapLineBytes) +
                         " bytes, found a longer one");
  }
}

// Moves what is left of the window to the front of the buffer and reads more after it; false
// at the end of the file (or of an in-memory text). The window never exceeds a line's bound
// here, so there is always room for a block.
bool LineCursor::refill() {
  if (!file_) return false;
  const std::size_t kept = window_.size();
  if (kept > 0) std::memmove(buffer_.data(), window_.data(), kept);
  const std::size_t n = file_->read(buffer_.data() + kept, buffer_.size() - kept);
  window_ = std::string_view(buffer_.data(), kept + n);
  return n > 0;
}

void LineCursor::skipByteOrderMark() {
  started_ = true;
  while (window_.size() < kUtf8Bom.size() && refill()) {
  }
  if (window_.substr(0, kUtf8Bom.size()) == kUtf8Bom) window_.remove_prefix(kUtf8Bom.size());
}

// Refuses control bytes and a byte-order mark past the start, so later messages only ever show
// text. Bytes >= 0x80 pass: a name may be UTF-8 or a Windows code page.
void LineCursor::requireText(const Line& line) const {
  // One branch-free (vectorized) pass clears most lines; the loop that names a byte runs only on
  // a line with a control byte, a tab among them, or a byte that may begin a byte-order mark.
  // The flag is a byte, as the text is: an unsigned int would widen every byte to 32-bit lanes.
  const char* text = line.text.data();
  unsigned char suspect = 0;
#pragma omp simd reduction(| : suspect)
  for (std::size_t i = 0; i < line.text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    suspect |= static_cast<unsigned char>(c < 0x20 || c == 0x7f || c == 0xEF);
  }
  if (suspect == 0) return;
  for (std::size_t i = 0; i < line.text.size(); ++i) {
    const auto c = static_cast<unsigned char>(line.text[i]);
    if ((c < 0x20 && !isSpace(line.text[i])) || c == 0x7f) {
      throw InputError(source_, line.number,
                       "expected text, found byte " + hexByte(c) + " (binary data?)");
    }
    if (c == 0xEF && line.text.substr(i, kUtf8Bom.size()) == kUtf8Bom) {
      throw InputError(source_, line.number,
                       "expected text, found a UTF-8 byte-order mark (EF BB BF), which may "
                       "only begin the file");
    }
  }
}

}  // namespace facemote::fap_text
