// Reading every FAP text dialect seen in the wild (docs/fap-format.md), line by line.
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_lines.h"
#include "core_cpu/frame_mask.h"

namespace facemote {
namespace {

using fap_text::hexByte;
using fap_text::isSpace;
using fap_text::Line;
using fap_text::trim;

constexpr int kGretaMaskWidth = kFapCount + 1;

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

// A token as an error message shows it: quoted, shortened, non-ASCII bytes escaped.
std::string quotedToken(std::string_view token) {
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

// from_chars does not take a leading '+'; writers in the wild may emit one. "+-5" keeps its '+'
// (and so stays no number).
std::string_view withoutPlus(std::string_view token) {
  if (token.size() > 1 && token.front() == '+' && token[1] != '-') token.remove_prefix(1);
  return token;
}

// The whole token as a T (double or int64_t); nullopt unless all of it is a T in range, in at
// most kMaxFapTokenBytes.
template <typename T>
std::optional<T> parseWhole(std::string_view token) {
  if (token.size() > kMaxFapTokenBytes) return std::nullopt;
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

std::optional<int64_t> parseNonNegative(std::string_view token) {
  std::optional<int64_t> value = parseWhole<int64_t>(token);
  return value && *value >= 0 ? value : std::nullopt;
}

// An optional '-' and at most 15 digits: an integer below 2^53, which a double holds exactly, so
// from_chars would give this very double ("-0" included: -0.0). Most FAP values are such (W2's
// clips hold 82 M), and this reads them several times faster. Reads from `p` up to the first
// byte that is no digit (or `end`) and leaves `p` there; nullopt for no digits or more than 15.
// Inlined: out of line, its pointer goes through memory on every digit (a third slower).
[[gnu::always_inline]] inline std::optional<double> readSmallInteger(const char*& p,
                                                                     const char* end) {
  const bool negative = p != end && *p == '-';
  p += negative ? 1 : 0;
  const char* const digits = p;
  std::uint64_t n = 0;  // unsigned: a long token wraps, harmlessly, before it is refused
  for (unsigned d; p != end && (d = static_cast<unsigned char>(*p) - unsigned{'0'}) < 10; ++p)
    n = n * 10 + d;
  const auto length = static_cast<std::size_t>(p - digits);
  if (length == 0 || length > 15) return std::nullopt;
  const auto value = static_cast<double>(n);
  return negative ? -value : value;
}

// The whole token as readSmallInteger reads it; nullopt for any other token.
std::optional<double> parseSmallInteger(std::string_view token) {
  const char* p = token.data();
  const char* const end = p + token.size();
  const std::optional<double> value = readSmallInteger(p, end);
  return p == end ? value : std::nullopt;
}

// A value as a float: one that rounds to a finite float, else nullopt. Below FLT_MAX + half an
// ulp (2^103) a double rounds to FLT_MAX, so "3.4028235e38", FLT_MAX printed to 8 digits as
// float writers do, reads as FLT_MAX; from there on it rounds to infinity.
std::optional<float> parseValue(std::string_view token) {
  constexpr double kMax = std::numeric_limits<float>::max();
  std::optional<double> value = parseSmallInteger(withoutPlus(token));
  if (!value) value = parseFinite(token);
  if (!value || std::fabs(*value) >= kMax + 0x1p103) return std::nullopt;
  return static_cast<float>(std::clamp(*value, -kMax, kMax));  // the rounding, done explicitly
}

bool looksDecimal(std::string_view token) {
  return token.find_first_of(".eE") != std::string_view::npos;
}

// The most frames a text of `bytes` can hold: a frame is a 68-entry mask line ("0 0 ... 0\n", 136
// bytes) plus a value line of at least two bytes.
int64_t maxFramesIn(int64_t bytes) {
  return bytes / (2 * kFapCount);
}

// The fields a value line holds after the frame number for a frame masked as `mask`.
std::size_t valueCount(const FrameMask& mask) {
  const int maskedIn = std::popcount(mask.low) + std::popcount(mask.high);
  return static_cast<std::size_t>(maskedIn) + (mask.has(1) ? kVisemeFields - 1 : 0) +
         (mask.has(2) ? kExpressionFields - 1 : 0);
}

// The most tokens a value line can hold: the frame number, FAP 1's 4 fields, FAP 2's 6, 66 values.
constexpr std::size_t kMaxPlainTokens = 1 + kVisemeFields + kExpressionFields + kFapCount - 2;

// The whitespace-separated tokens of `text` read as parseSmallInteger reads them, at most
// out.size() of them: how many, or nullopt when one is not such an integer or there are more.
// One pass over the bytes, each token read where it is found (the fast path of most value
// lines; splitTokens' vector is for the general path).
std::optional<std::size_t> scanSmallIntegers(std::string_view text,
                                             std::array<double, kMaxPlainTokens>& out) {
  std::size_t count = 0;
  const char* p = text.data();
  const char* const end = p + text.size();
  for (;;) {
    while (p != end && isSpace(*p)) ++p;
    if (p == end) return count;
    const std::optional<double> value = readSmallInteger(p, end);
    if (!value || (p != end && !isSpace(*p)) || count == out.size()) return std::nullopt;
    out[count++] = *value;
  }
}

// Four mask entries as their 8 bytes "d d d d " are (each d '0' or '1', a space after each),
// as the bits of FAPs k + 1 to k + 4 in bits 0 to 3; nullopt for any other 8 bytes. Read as one
// little-endian word: the digits in bytes 0, 2, 4, 6 and their low bits moved together by one
// multiplication, whose four partial products of interest land on bits 48 to 51 without carries.
std::optional<std::uint64_t> plainMaskEntries(const char* bytes) {
  std::uint64_t word = 0;
  std::memcpy(&word, bytes, sizeof word);
  if constexpr (std::endian::native == std::endian::big) word = __builtin_bswap64(word);
  constexpr std::uint64_t kDigitHigh = 0x00FE00FE00FE00FEull, kDigits = 0x0030003000300030ull;
  constexpr std::uint64_t kSpaceBytes = 0xFF00FF00FF00FF00ull, kSpaces = 0x2000200020002000ull;
  if ((word & kDigitHigh) != kDigits || (word & kSpaceBytes) != kSpaces) return std::nullopt;
  constexpr std::uint64_t kGather = (1ull << 48) | (1ull << 33) | (1ull << 18) | (1ull << 3);
  return ((word & 0x0001000100010001ull) * kGather >> 48) & 0xFu;
}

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
  if (!fps || !acceptedFps(*fps)) {
    throw InputError(
        source, line.number,
        "expected fps as a number " + acceptedFpsText() + ", found " + quotedToken(fpsToken));
  }
  std::optional<int64_t> frames = parseNonNegative(countToken);
  if (!frames) {
    throw InputError(
        source, line.number,
        "expected the frame count as a non-negative integer, found " + quotedToken(countToken));
  }
  header.fps = *fps;
  header.frames = *frames;
  return header;
}

// The version and the name are bounded, so everything read can be written back within the
// reader's limits (the writer's header line is at most ~4.3 KB).
void requireBoundedHeader(const Header& header, const Line& line, const std::string& source) {
  if (header.version.size() > kMaxFapTokenBytes) {
    throw InputError(source, line.number,
                     "expected a version of at most " + std::to_string(kMaxFapTokenBytes) +
                         " bytes, found " + std::to_string(header.version.size()));
  }
  if (header.name.size() > kMaxFapNameBytes) {
    throw InputError(source, line.number,
                     "expected a name of at most " + std::to_string(kMaxFapNameBytes) +
                         " bytes, found " + std::to_string(header.name.size()));
  }
}

// Parses the frames after the header into a Clip. One instance per parse.
class FapParser {
 public:
  FapParser(std::string_view text, const std::string& source)
      : source_(source),
        bytes_(static_cast<int64_t>(text.size())),
        cursor_(text, source, clip_.dialect) {}
  FapParser(fap_text::FapFile& file, const std::string& source)
      : source_(source), bytes_(file.size()), cursor_(file, source, clip_.dialect) {}

  Clip parse() {
    std::optional<Line> headerLine = cursor_.nextContent();
    if (!headerLine) {
      throw InputError(
          source_, 0,
          std::string("expected a header \"version name fps nframes\", found ") +
              (cursor_.lastLine() == 0 ? "an empty file" : "only blank or comment lines"));
    }
    Header header = parseHeader(*headerLine, source_);
    requireBoundedHeader(header, *headerLine, source_);
    clip_.version = header.version;
    clip_.name = header.name;
    clip_.fps = header.fps;
    // The text, not the header, bounds what is reserved: a header may claim 10^12 frames.
    clip_.reserve(static_cast<int>(std::min(header.frames, maxFramesIn(bytes_))));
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
  void noteTrailingSpace(const Line& line) {
    if (!line.text.empty() && isSpace(line.text.back())) clip_.dialect.trailingSpaces = true;
  }

  void readFrame(const Line& maskLine, int64_t headerFrames) {
    int frame = clip_.frames;
    clip_.resize(frame + 1);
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
    if (readPlainMask(line.text, frame)) return;
    splitTokens(line.text, tokens_);
    if (tokens_.size() != kFapCount && tokens_.size() != kGretaMaskWidth) {
      throw InputError(source_, line.number,
                       "expected a mask of 68 entries (or 69 ending in 0, as Greta writes), "
                       "found " +
                           std::to_string(tokens_.size()) + " entries");
    }
    if (tokens_.size() == kGretaMaskWidth) {
      if (tokens_.back() != "0") {
        throw InputError(
            source_, line.number,
            "expected the 69th mask entry to be 0, found " + quotedToken(tokens_.back()));
      }
      clip_.dialect.maskWidth = kGretaMaskWidth;
    }
    for (int fap = 1; fap <= kFapCount; ++fap) {
      std::string_view entry = tokens_[fap - 1];
      if (entry != "0" && entry != "1") {
        throw InputError(source_, line.number,
                         "expected mask entry 0 or 1 for FAP " + std::to_string(fap) + ", found " +
                             quotedToken(entry));
      }
      clip_.setMasked(frame, fap, entry == "1");
    }
  }

  // A mask line as writers emit it (more than half of a clip's bytes): 68 entries of one digit
  // 0 or 1, or Greta's 69 ending in 0, one space between, trailing whitespace aside. Sets the
  // frame's bits four entries (8 bytes) at a time and returns true; false for any other line,
  // which readMask's general path reads the same way or refuses, naming what is wrong.
  bool readPlainMask(std::string_view text, int frame) {
    while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
    constexpr std::size_t kPlain = 2 * kFapCount - 1, kGreta = 2 * kGretaMaskWidth - 1;
    if (text.size() != kPlain && (text.size() != kGreta || text.back() != '0')) return false;
    FrameMask bits;
    bool plain = true;
    for (int group = 0; group < 16; ++group) {  // FAPs 1 to 64, bytes 0 to 127
      const std::optional<std::uint64_t> four = plainMaskEntries(text.data() + 8 * group);
      plain = plain && four.has_value();
      bits.low |= four.value_or(0) << (4 * group);
    }
    for (int k = 64; k < kFapCount; ++k) {  // FAPs 65 to 68: the last is followed by the end
      const char entry = text[2 * static_cast<std::size_t>(k)];
      const std::size_t after = 2 * static_cast<std::size_t>(k) + 1;
      plain =
          plain && (entry == '0' || entry == '1') && (after == text.size() || text[after] == ' ');
      bits.set(k + 1, entry == '1');
    }
    if (!plain) return false;
    if (text.size() == kGreta) clip_.dialect.maskWidth = kGretaMaskWidth;
    const std::size_t first = Clip::index(frame, 1);  // the new frame's bits are all 0
    clip_.mask.setBits(first, bits.low);
    clip_.mask.setBits(first + 64, bits.high);
    return true;
  }

  void readFrameNumber(const Line& line, int frame, int64_t headerFrames) {
    std::optional<int64_t> number = parseNonNegative(tokens_.front());
    if (number == frame) return;
    std::string message = "expected frame number " + std::to_string(frame) +
                          " (frames are numbered 0, 1, 2, ... in order), found " +
                          quotedToken(tokens_.front());
    if (number && *number >= headerFrames) {
      message += ", beyond the header's " + std::to_string(headerFrames) + " frames";
    }
    throw InputError(source_, line.number, message);
  }

  // The values of the frame's masked-in FAPs in FAP order: FAP 1's fields, FAP 2's, then one
  // value each, taken from the mask's bits rather than by testing all 68.
  void readValues(const Line& line, int frame, int64_t headerFrames) {
    noteTrailingSpace(line);
    const FrameMask mask = frameMask(clip_, frame);
    if (readPlainValues(line.text, frame, mask)) return;
    splitTokens(line.text, tokens_);
    readFrameNumber(line, frame, headerFrames);
    requireValueCount(line, mask);
    std::size_t next = 1;
    storeValues(frame, mask,
                [&](int fap, int field) { return readNumber(line, tokens_[next++], fap, field); });
  }

  // A value line of the frame's number and as many values as the mask asks, every token an
  // integer of at most 15 digits (most lines): read in one pass, returning true. False, having
  // changed nothing, for any other line, which readValues' general path reads the same way or
  // refuses, naming what is wrong.
  bool readPlainValues(std::string_view text, int frame, const FrameMask& mask) {
    std::array<double, kMaxPlainTokens> values;
    const std::optional<std::size_t> count = scanSmallIntegers(text, values);
    if (!count || *count != 1 + valueCount(mask) || values[0] != frame) return false;
    std::size_t next = 1;
    storeValues(frame, mask, [&](int, int) { return static_cast<float>(values[next++]); });
    return true;
  }

  // Stores value(fap, field) of each masked-in FAP's fields in FAP order.
  template <typename Value>
  void storeValues(int frame, const FrameMask& mask, Value value) {
    if (mask.has(1)) {
      VisemeFields viseme{};
      for (int field = 0; field < kVisemeFields; ++field) viseme[field] = value(1, field);
      clip_.setViseme(frame, viseme);
    }
    if (mask.has(2)) {
      ExpressionFields expression{};
      for (int field = 0; field < kExpressionFields; ++field) expression[field] = value(2, field);
      clip_.setExpression(frame, expression);
    }
    float* row = &clip_.values[Clip::index(frame, 1)];
    const std::uint64_t low = mask.low & ~std::uint64_t{3};  // FAPs 3 to 64
    for (const auto& [word, base] : {std::pair{low, 0}, std::pair{mask.high, 64}}) {
      for (std::uint64_t bits = word; bits != 0; bits &= bits - 1) {
        const int k = base + std::countr_zero(bits);  // FAP k + 1
        row[k] = value(k + 1, 0);
      }
    }
  }

  void requireValueCount(const Line& line, const FrameMask& mask) {
    const bool highLevel = mask.has(1) || mask.has(2);
    const int maskedIn = std::popcount(mask.low) + std::popcount(mask.high);
    const size_t expected = valueCount(mask);
    size_t found = tokens_.size() - 1;
    if (found == expected) return;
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
      const bool tooLong = token.size() > kMaxFapTokenBytes;
      throw InputError(
          source_, line.number,
          "expected a finite number" +
              (tooLong ? " of at most " + std::to_string(kMaxFapTokenBytes) + " bytes"
                       : std::string()) +
              " for " + what + ", found " +
              (tooLong ? std::to_string(token.size()) + " bytes" : quotedToken(token)));
    }
    if (looksDecimal(token)) clip_.dialect.decimals = true;
    return *value;
  }

  const std::string& source_;
  int64_t bytes_;  // the text's size, which bounds what is reserved
  Clip clip_;
  fap_text::LineCursor cursor_;
  std::vector<std::string_view> tokens_;
};

}  // namespace

Clip parseFap(std::string_view text, const std::string& source) {
  if (text.size() > static_cast<size_t>(kMaxFapFileBytes)) {
    throw InputError(source, 0,
                     "expected a FAP text of at most " + std::to_string(kMaxFapFileBytes) +
                         " bytes, found " + std::to_string(text.size()) + " bytes");
  }
  return FapParser(text, source).parse();
}

Clip readFap(const std::string& path) {
  fap_text::FapFile file(path);
  return FapParser(file, path).parse();
}

}  // namespace facemote
