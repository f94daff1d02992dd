// Reading every FAP text dialect seen in the wild (docs/fap-format.md).
#include "core_cpu/fap_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "core_cpu/error.h"

namespace facemote {
namespace {

constexpr int kGretaMaskWidth = kFapCount + 1;

// One line of the text without its terminator, with its 1-based number.
struct Line {
  std::string_view text;
  int number = 0;
};

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

// Splits on whitespace into `out` (reused across lines so parsing a frame does not allocate).
void splitTokens(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    size_t start = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
}

std::string hexByte(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", c);
  return buf;
}

// A token as an error message shows it: quoted, shortened, non-ASCII bytes escaped.
std::string quoted(std::string_view token) {
  constexpr size_t kMaxShown = 24;
  std::string out = "\"";
  for (size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    auto c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? std::string(1, static_cast<char>(c))
                                   : "\\x" + hexByte(c).substr(2);
  }
  if (token.size() > kMaxShown) out += "...";
  return out + "\"";
}

// from_chars does not take a leading '+'; writers in the wild may emit one.
std::string_view withoutPlus(std::string_view token) {
  if (token.size() > 1 && token.front() == '+') token.remove_prefix(1);
  return token;
}

// The whole token as a T (double or int64_t); nullopt unless all of it is a T in range.
template <typename T>
std::optional<T> parseWhole(std::string_view token) {
  token = withoutPlus(token);
  T value{};
  auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

// A finite double; nullopt for text, NaN, infinities and overflow.
std::optional<double> parseFinite(std::string_view token) {
  std::optional<double> value = parseWhole<double>(token);
  return value && std::isfinite(*value) ? value : std::nullopt;
}

std::optional<int64_t> parseCount(std::string_view token) {
  std::optional<int64_t> value = parseWhole<int64_t>(token);
  return value && *value >= 0 ? value : std::nullopt;
}

// A value as a float: finite and within float range, else nullopt.
std::optional<float> parseValue(std::string_view token) {
  std::optional<double> value = parseFinite(token);
  if (!value || std::fabs(*value) > std::numeric_limits<float>::max()) return std::nullopt;
  return static_cast<float>(*value);
}

bool looksDecimal(std::string_view token) {
  return token.find_first_of(".eE") != std::string_view::npos;
}

// Rejects NUL and other control bytes up front, so later messages only ever show text. Bytes
// >= 0x80 pass: a name may be UTF-8 or a Windows code page.
void requireText(std::string_view text, const std::string& source) {
  int line = 1;
  for (char ch : text) {
    auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      ++line;
    } else if ((c < 0x20 && !isSpace(ch)) || c == 0x7f) {
      throw InputError(source, line, "expected text, found byte " + hexByte(c) + " (binary data?)");
    }
  }
}

// The most frames `text` can hold: a frame is a 68-entry mask line ("0 0 ... 0\n", 136 bytes)
// plus a value line of at least two bytes.
int64_t maxFramesIn(std::string_view text) {
  return static_cast<int64_t>(text.size() / (2 * kFapCount));
}

// Walks the text line by line, skipping blank and '#' lines and noting line endings and comments.
class LineCursor {
 public:
  LineCursor(std::string_view text, Dialect& dialect) : rest_(text), dialect_(dialect) {}

  // The next line that is neither blank nor a comment; nullopt at the end of the text.
  std::optional<Line> nextContent() {
    while (!rest_.empty()) {
      Line line = take();
      std::string_view content = trim(line.text);
      if (content.empty()) continue;
      if (content.front() == '#') {
        dialect_.comments = true;
        continue;
      }
      return line;
    }
    return std::nullopt;
  }
  // Number of the last line taken (the last line of the file once nextContent() ran out).
  int lastLine() const { return number_; }

 private:
  Line take() {
    size_t end = rest_.find('\n');
    std::string_view raw = rest_.substr(0, end);
    rest_ = end == std::string_view::npos ? std::string_view() : rest_.substr(end + 1);
    if (!raw.empty() && raw.back() == '\r') {
      dialect_.crlf = dialect_.crlf || end != std::string_view::npos;
      raw.remove_suffix(1);
    }
    return {raw, ++number_};
  }

  std::string_view rest_;
  Dialect& dialect_;
  int number_ = 0;
};

struct Header {
  std::string version;
  std::string name;
  double fps = 0;
  int64_t frames = 0;
};

// "version name fps nframes": the name is everything between the first token and the last two,
// so it may contain spaces (Greta's "AU Interpolation_7.fap").
Header parseHeader(const Line& line, const std::string& source) {
  std::vector<std::string_view> tokens;
  splitTokens(line.text, tokens);
  if (tokens.size() < 4) {
    throw InputError(source, line.number,
                     "expected a header \"version name fps nframes\" (4 or more fields), found " +
                         std::to_string(tokens.size()));
  }
  std::string_view fpsToken = tokens[tokens.size() - 2];
  std::string_view countToken = tokens.back();
  const char* nameBegin = tokens.front().data() + tokens.front().size();
  Header header;
  header.version = tokens.front();
  header.name = trim(std::string_view(nameBegin, static_cast<size_t>(fpsToken.data() - nameBegin)));
  std::optional<double> fps = parseFinite(fpsToken);
  if (!fps || *fps <= 0) {
    throw InputError(source, line.number,
                     "expected fps as a finite number > 0, found " + quoted(fpsToken));
  }
  std::optional<int64_t> frames = parseCount(countToken);
  if (!frames) {
    throw InputError(
        source, line.number,
        "expected the frame count as a non-negative integer, found " + quoted(countToken));
  }
  header.fps = *fps;
  header.frames = *frames;
  return header;
}

// Parses the frames after the header into a Clip. One instance per parse.
class FapParser {
 public:
  FapParser(std::string_view text, const std::string& source)
      : text_(text), source_(source), cursor_(text, clip_.dialect) {}

  Clip parse() {
    std::optional<Line> headerLine = cursor_.nextContent();
    if (!headerLine) {
      throw InputError(source_, 0,
                       std::string("expected a header \"version name fps nframes\", found ") +
                           (text_.empty() ? "an empty file" : "only blank or comment lines"));
    }
    Header header = parseHeader(*headerLine, source_);
    clip_.version = header.version;
    clip_.name = header.name;
    clip_.fps = header.fps;
    // The text, not the header, bounds what is reserved: a header may claim 10^12 frames.
    reserveFrames(std::min(header.frames, maxFramesIn(text_)));
    while (std::optional<Line> maskLine = cursor_.nextContent()) {
      if (clip_.frames >= header.frames) {
        throw InputError(source_, maskLine->number,
                         "expected end of file after the " + std::to_string(header.frames) +
                             " frames the header declares, found more lines");
      }
      readFrame(*maskLine, header.frames);
    }
    if (clip_.frames < header.frames) {
      throw InputError(source_, headerLine->number,
                       "expected " + std::to_string(header.frames) +
                           " frames as the header declares, found " + std::to_string(clip_.frames) +
                           " (file ends at line " + std::to_string(cursor_.lastLine()) + ")");
    }
    holdMaskedOut(clip_);
    return std::move(clip_);
  }

 private:
  void reserveFrames(int64_t n) {
    auto frames = static_cast<size_t>(n);
    clip_.values.reserve(frames * kFapCount);
    clip_.mask.reserve(frames * kFapCount);
    clip_.viseme.reserve(frames);
    clip_.expression.reserve(frames);
  }

  void appendFrame() {
    ++clip_.frames;
    clip_.values.resize(clip_.values.size() + kFapCount, 0.0f);
    clip_.mask.resize(clip_.mask.size() + kFapCount, 0);
    clip_.viseme.emplace_back();
    clip_.expression.emplace_back();
  }

  void noteTrailingSpace(const Line& line) {
    if (!line.text.empty() && isSpace(line.text.back())) clip_.dialect.trailingSpaces = true;
  }

  void readFrame(const Line& maskLine, int64_t headerFrames) {
    int frame = clip_.frames;
    appendFrame();
    readMask(maskLine, frame);
    std::optional<Line> valueLine = cursor_.nextContent();
    if (!valueLine) {
      throw InputError(source_, maskLine.number,
                       "expected a value line for frame " + std::to_string(frame) +
                           " after this mask line, found end of file");
    }
    readValues(*valueLine, frame, headerFrames);
  }

  void readMask(const Line& line, int frame) {
    noteTrailingSpace(line);
    splitTokens(line.text, tokens_);
    if (tokens_.size() != kFapCount && tokens_.size() != kGretaMaskWidth) {
      throw InputError(source_, line.number,
                       "expected a mask of 68 entries (or 69 ending in 0, as Greta writes), "
                       "found " +
                           std::to_string(tokens_.size()) + " entries");
    }
    if (tokens_.size() == kGretaMaskWidth) {
      if (tokens_.back() != "0") {
        throw InputError(source_, line.number,
                         "expected the 69th mask entry to be 0, found " + quoted(tokens_.back()));
      }
      clip_.dialect.maskWidth = kGretaMaskWidth;
    }
    for (int fap = 1; fap <= kFapCount; ++fap) {
      std::string_view entry = tokens_[fap - 1];
      if (entry != "0" && entry != "1") {
        throw InputError(source_, line.number,
                         "expected mask entry 0 or 1 for FAP " + std::to_string(fap) + ", found " +
                             quoted(entry));
      }
      clip_.mask[Clip::index(frame, fap)] = entry == "1" ? 1 : 0;
    }
  }

  void readFrameNumber(const Line& line, int frame, int64_t headerFrames) {
    std::optional<int64_t> number = parseCount(tokens_.front());
    if (number == frame) return;
    std::string message = "expected frame number " + std::to_string(frame) +
                          " (frames are numbered 0, 1, 2, ... in order), found " +
                          quoted(tokens_.front());
    if (number && *number >= headerFrames) {
      message += ", beyond the header's " + std::to_string(headerFrames) + " frames";
    }
    throw InputError(source_, line.number, message);
  }

  void readValues(const Line& line, int frame, int64_t headerFrames) {
    noteTrailingSpace(line);
    splitTokens(line.text, tokens_);
    readFrameNumber(line, frame, headerFrames);
    requireValueCount(line, frame);
    size_t next = 1;
    for (int fap = 1; fap <= kFapCount; ++fap) {
      if (!clip_.masked(frame, fap)) continue;
      float* fields = fap == 1   ? clip_.viseme[frame].data()
                      : fap == 2 ? clip_.expression[frame].data()
                                 : &clip_.value(frame, fap);
      for (int field = 0; field < fapFieldCount(fap); ++field) {
        fields[field] = readNumber(line, tokens_[next++], fap, field);
      }
    }
  }

  void requireValueCount(const Line& line, int frame) {
    int maskedIn = 0;
    size_t expected = 0;
    for (int fap = 1; fap <= kFapCount; ++fap) {
      if (!clip_.masked(frame, fap)) continue;
      ++maskedIn;
      expected += static_cast<size_t>(fapFieldCount(fap));
    }
    size_t found = tokens_.size() - 1;
    if (found == expected) return;
    bool highLevel = clip_.masked(frame, 1) || clip_.masked(frame, 2);
    throw InputError(source_, line.number,
                     "expected " + std::to_string(expected) +
                         " values after the frame number for " + std::to_string(maskedIn) +
                         " masked-in FAPs" +
                         (highLevel ? " (FAP 1 has 4 fields, FAP 2 has 6)" : "") + ", found " +
                         std::to_string(found));
  }

  float readNumber(const Line& line, std::string_view token, int fap, int field) {
    std::optional<float> value = parseValue(token);
    if (!value) {
      std::string what = "FAP " + std::to_string(fap) + " (" + std::string(fapInfo(fap).name) + ")";
      if (fap <= 2) what += " field " + std::to_string(field + 1);
      throw InputError(source_, line.number,
                       "expected a finite number for " + what + ", found " + quoted(token));
    }
    if (looksDecimal(token)) clip_.dialect.decimals = true;
    return *value;
  }

  std::string_view text_;
  const std::string& source_;
  Clip clip_;
  LineCursor cursor_;
  std::vector<std::string_view> tokens_;
};

std::string errnoText(int err) {
  return std::error_code(err, std::generic_category()).message();
}

// Closes a descriptor on every path out of readTextFile.
struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};

// The whole file, refusing non-regular files (a FIFO would hang) and files over the limit.
std::string readTextFile(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, "cannot open: " + errnoText(errno));
  FdCloser closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, 0, "cannot stat: " + errnoText(errno));
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path, 0,
                     S_ISDIR(st.st_mode) ? "expected a regular file, found a directory"
                                         : "expected a regular file, found a device, "
                                           "FIFO or socket");
  }
  auto tooLarge = [&](const std::string& found) {
    return InputError(path, 0,
                      "expected a FAP file of at most " + std::to_string(kMaxFapFileBytes) +
                          " bytes, found " + found);
  };
  if (st.st_size > kMaxFapFileBytes) throw tooLarge(std::to_string(st.st_size) + " bytes");
  std::string text;
  text.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, 0, "cannot read: " + errnoText(errno));
    if (n == 0) break;
    // The file may grow while it is read; the limit holds for what is actually read.
    if (static_cast<int64_t>(text.size()) + n > kMaxFapFileBytes)
      throw tooLarge("more (it grew while read)");
    text.append(buf, static_cast<size_t>(n));
  }
  return text;
}

}  // namespace

Clip parseFap(std::string_view text, const std::string& source) {
  constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  requireText(text, source);
  return FapParser(text, source).parse();
}

Clip readFap(const std::string& path) {
  return parseFap(readTextFile(path), path);
}

}  // namespace facemote
