// Writing the portable FAP dialect (docs/fap-format.md): what every reader in the wild accepts.
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/frame_mask.h"

namespace facemote {
namespace {

bool isSpaceOrNewline(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// `s` as one token the reader reads back unchanged: each whitespace or control byte, and each
// UTF-8 byte-order mark (which the reader refuses past the file's first bytes), becomes '_'.
std::string oneToken(std::string_view s, std::string_view fallback) {
  constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (s.substr(i, kUtf8Bom.size()) == kUtf8Bom) {
      out += '_';
      i += kUtf8Bom.size() - 1;
    } else {
      out += isSpaceOrNewline(s[i]) || c < 0x20 || c == 0x7f ? '_' : s[i];
    }
  }
  return out.empty() ? std::string(fallback) : out;
}

void appendShortest(std::string& out, double value) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, end);
}

// The most bytes one rounded value takes: FLT_MAX in fixed notation is 39 digits, and a sign.
constexpr std::size_t kMaxValueBytes = 40;

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// `n` in decimal at `at`, as std::to_chars writes it; returns the end. Values up to 9,999 (nearly
// every one written) without a call or a loop.
inline char* writeDecimal(char* at, std::uint32_t n) {
  if (n < 10) {
    *at = static_cast<char>('0' + n);
    return at + 1;
  }
  if (n < 100) {
    std::memcpy(at, &kDigitPairs[2 * n], 2);
    return at + 2;
  }
  if (n < 1000) {
    *at = static_cast<char>('0' + n / 100);
    std::memcpy(at + 1, &kDigitPairs[2 * (n % 100)], 2);
    return at + 3;
  }
  if (n < 10000) {
    std::memcpy(at, &kDigitPairs[2 * (n / 100)], 2);
    std::memcpy(at + 2, &kDigitPairs[2 * (n % 100)], 2);
    return at + 4;
  }
  return std::to_chars(at, at + 10, n).ptr;
}

inline char* writeInteger(char* at, std::int32_t value) {
  *at = '-';
  at += value < 0 ? 1 : 0;
  const auto magnitude = static_cast<std::uint32_t>(value);
  return writeDecimal(at, value < 0 ? 0u - magnitude : magnitude);
}

// writeWritten's rare cases: a value not finite (refused), or of 2^31 or more.
[[gnu::noinline]] char* writeLargeWritten(char* at, float written, int frame, int fap) {
  if (!std::isfinite(written)) {
    throw std::invalid_argument("formatFap: frame " + std::to_string(frame) + " FAP " +
                                std::to_string(fap) + " is not finite");
  }
  const double whole = written;
  return std::abs(whole) < 1e18
             ? std::to_chars(at, at + kMaxValueBytes, static_cast<std::int64_t>(whole)).ptr
             : std::to_chars(at, at + kMaxValueBytes, whole, std::chars_format::fixed, 0).ptr;
}

// Writes `written` (a value as writtenValue gives it: an integer, or not finite) at `at` ("-0"
// never appears) and returns the end.
inline char* writeWritten(char* at, float written, int frame, int fap) {
  if (std::abs(written) < 2147483648.0f)
    return writeInteger(at, static_cast<std::int32_t>(written));
  return writeLargeWritten(at, written, frame, fap);
}

void requireWritable(const Clip& clip) {
  auto frames = static_cast<size_t>(clip.frames);
  if (clip.frames < 0 || clip.values.size() != frames * kFapCount ||
      clip.mask.size() != frames * kFapCount || clip.visemes.endFrame() > clip.frames ||
      clip.expressions.endFrame() > clip.frames) {
    throw std::invalid_argument("formatFap: clip arrays do not match its frame count");
  }
  if (!acceptedFps(clip.fps)) {  // the reader would refuse the file
    throw std::invalid_argument("formatFap: " + refusedFpsText(clip.fps));
  }
  if (clip.version.size() > kMaxFapTokenBytes || clip.name.size() > kMaxFapNameBytes) {
    throw std::invalid_argument("formatFap: version or name longer than the reader reads");
  }
}

// A frame's kFapCount values as written (writtenValue; FAP 1/2's slots unused), computed for
// the whole row at once: a loop the compiler vectorizes.
using WrittenRow = std::array<float, kFapCount>;

void writeRow(const float* __restrict row, float* __restrict written) {
  for (int k = 0; k < kFapCount; ++k) written[k] = writtenValue(row[k]);
}

// The widened masks of one output, a frame at a time (MaskWidening, on written values).
class WidenedMask {
 public:
  FrameMask next(const Clip& input, const WrittenRow& written, int f) {
    writeRow(&input.values[Clip::index(f, 1)], input_.data());
    return widening_.next(frameMask(input, f), differingValues(written.data(), input_.data()));
  }

 private:
  WrittenRow input_{};
  MaskWidening widening_;
};

// Each 4 bits of a mask (lowest first) as their text: "b b b b ".
constexpr auto kNibbleText = [] {
  std::array<std::array<char, 8>, 16> text{};
  for (unsigned n = 0; n < 16; ++n) {
    for (unsigned b = 0; b < 4; ++b) {
      text[n][2 * b] = (n >> b) & 1u ? '1' : '0';
      text[n][2 * b + 1] = ' ';
    }
  }
  return text;
}();

char* writeMaskLine(char* at, FrameMask mask) {
  for (int k = 0; k < 16; ++k)
    std::memcpy(at + 8 * k, kNibbleText[(mask.low >> (4 * k)) & 0xFu].data(), 8);
  std::memcpy(at + 128, kNibbleText[mask.high].data(), 8);
  static_assert(kFapCount == 68, "a mask line is 17 nibbles");
  at[2 * kFapCount - 1] = '\n';
  return at + 2 * kFapCount;
}

// The values of the FAPs `bits` names, FAP `firstFap` + k written[k] for bit k.
char* writeValues(char* at, const float* written, std::uint64_t bits, int firstFap, int f) {
  while (bits != 0) {
    const int k = std::countr_zero(bits);
    bits &= bits - 1;
    *at++ = ' ';
    at = writeWritten(at, written[k], f, firstFap + k);
  }
  return at;
}

template <std::size_t N>
char* writeFields(char* at, const std::array<float, N>& fields, int f, int fap) {
  for (float field : fields) {
    *at++ = ' ';
    at = writeWritten(at, writtenValue(field), f, fap);
  }
  return at;
}

constexpr std::size_t kMaxFrameNumberBytes = 10;  // INT_MAX
// The most bytes a frame's two lines take: every FAP masked in, every value at its longest.
constexpr std::size_t kMaxFrameBytes =
    2 * kFapCount + kMaxFrameNumberBytes +
    (kFapCount - 2 + kVisemeFields + kExpressionFields) * (1 + kMaxValueBytes) + 1;

// Writes frame `f`'s mask line and value line at `at`, which has kMaxFrameBytes of room, and
// returns the end: `mask` and, for FAPs 3 to 68, `written`; FAP 1/2's fields are `clip`'s.
char* writeFrame(char* at, const Clip& clip, const WrittenRow& written, FrameMask mask, int f) {
  at = writeMaskLine(at, mask);
  at = writeDecimal(at, static_cast<std::uint32_t>(f));
  if (mask.low & 1u) at = writeFields(at, clip.viseme(f), f, 1);
  if (mask.low & 2u) at = writeFields(at, clip.expression(f), f, 2);
  at = writeValues(at, written.data(), mask.low & ~std::uint64_t{3}, 1, f);
  at = writeValues(at, written.data() + 64, mask.high, 65, f);
  *at++ = '\n';
  return at;
}

// Appends every frame's text, the values of FAPs 3 to 68 from `values` (frames x kFapCount), the
// masks `clip`'s or, when `widened`, WidenedMask's: each frame is written through a pointer into
// a buffer on the stack and appended whole, not a byte or a number at a time.
void appendFrames(std::string& out, const Clip& clip, const float* values, bool widened) {
  out.reserve(out.size() + static_cast<std::size_t>(clip.frames) * (2 * kFapCount + 256));
  std::array<char, kMaxFrameBytes> frame;
  WrittenRow written;
  WidenedMask widening;
  for (int f = 0; f < clip.frames; ++f) {
    writeRow(values + Clip::index(f, 1), written.data());
    const FrameMask mask = widened ? widening.next(clip, written, f) : frameMask(clip, f);
    const char* end = writeFrame(frame.data(), clip, written, mask, f);
    out.append(frame.data(), static_cast<std::size_t>(end - frame.data()));
  }
}

// The header line: version, name, fps, frame count.
std::string headerLine(const Clip& clip) {
  std::string out = oneToken(clip.version, "2.1");
  if (out.front() == '#') out.front() = '_';  // a header line starting with '#' is a comment
  out += ' ' + oneToken(clip.name, "facemote") + ' ';
  appendShortest(out, clip.fps);
  out += ' ' + std::to_string(clip.frames) + '\n';
  return out;
}

}  // namespace

float fapFileValue(float value) {
  if (!std::isfinite(value)) throw std::invalid_argument("fapFileValue: value is not finite");
  return writtenValue(value);
}

std::string formatFap(const Clip& clip) {
  requireWritable(clip);
  std::string out = headerLine(clip);
  appendFrames(out, clip, clip.values.data(), false);
  return out;
}

std::string formatOutputFap(const Clip& input, std::span<const float> values, bool widened) {
  requireWritable(input);
  if (values.size() != input.values.size()) {
    throw std::invalid_argument(
        "formatOutputFap: the output's values do not match its input's frames");
  }
  std::string out = headerLine(input);
  appendFrames(out, input, values.data(), widened);
  return out;
}

void writeFap(const Clip& clip, const std::string& path) {
  writeFileAtomic(path, formatFap(clip));
}

}  // namespace facemote
