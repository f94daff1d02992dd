// Writing the portable FAP dialect (docs/fap-format.md): what every reader in the wild accepts.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core_cpu/fap_io.h"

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

// Writes fapFileValue(value) as an integer at `at` ("-0" never appears) and returns the end.
char* writeRounded(char* at, float value, int frame, int fap) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("formatFap: frame " + std::to_string(frame) + " FAP " +
                                std::to_string(fap) + " is not finite");
  }
  if (std::abs(value) < kFractionalBelow) {
    return std::to_chars(at, at + kMaxValueBytes, roundedHalfAway(value)).ptr;
  }
  const double whole = value;  // an integer already
  return std::abs(whole) < 1e18
             ? std::to_chars(at, at + kMaxValueBytes, static_cast<std::int64_t>(whole)).ptr
             : std::to_chars(at, at + kMaxValueBytes, whole, std::chars_format::fixed, 0).ptr;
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

// Which FAPs frame `f` has masked in ([fap - 1]).
std::array<bool, kFapCount> frameMask(const Clip& clip, int f) {
  std::array<bool, kFapCount> in{};
  for (int fap = 1; fap <= kFapCount; ++fap) in[fap - 1] = clip.masked(f, fap);
  return in;
}

constexpr std::size_t kMaxFrameNumberBytes = 10;  // INT_MAX
// The most bytes a frame's two lines take: every FAP masked in, every value at its longest.
constexpr std::size_t kMaxFrameBytes =
    2 * kFapCount + kMaxFrameNumberBytes +
    (kFapCount - 2 + kVisemeFields + kExpressionFields) * (1 + kMaxValueBytes) + 1;

// Writes frame `f`'s mask line and value line at `at`, which has kMaxFrameBytes of room, and
// returns the end.
char* writeFrame(char* at, const Clip& clip, int f) {
  const std::array<bool, kFapCount> in = frameMask(clip, f);
  for (int fap = 1; fap <= kFapCount; ++fap) {
    *at++ = in[fap - 1] ? '1' : '0';
    *at++ = fap < kFapCount ? ' ' : '\n';
  }
  at = std::to_chars(at, at + kMaxFrameNumberBytes, f).ptr;
  const VisemeFields viseme = in[0] ? clip.viseme(f) : VisemeFields{};
  const ExpressionFields expression = in[1] ? clip.expression(f) : ExpressionFields{};
  for (int fap = 1; fap <= kFapCount; ++fap) {
    if (!in[fap - 1]) continue;
    const float* values = fap == 1   ? viseme.data()
                          : fap == 2 ? expression.data()
                                     : &clip.values[Clip::index(f, fap)];
    for (int field = 0; field < fapFieldCount(fap); ++field) {
      *at++ = ' ';
      at = writeRounded(at, values[field], f, fap);
    }
  }
  *at++ = '\n';
  return at;
}

// Appends every frame's text: each frame is written through a pointer into a buffer on the
// stack and appended whole, not a byte or a number at a time.
void appendFrames(std::string& out, const Clip& clip) {
  out.reserve(out.size() + static_cast<std::size_t>(clip.frames) * (2 * kFapCount + 256));
  std::array<char, kMaxFrameBytes> frame;
  for (int f = 0; f < clip.frames; ++f) {
    const char* end = writeFrame(frame.data(), clip, f);
    out.append(frame.data(), static_cast<std::size_t>(end - frame.data()));
  }
}

}  // namespace

float fapFileValue(float value) {
  if (!std::isfinite(value)) throw std::invalid_argument("fapFileValue: value is not finite");
  return writtenValue(value);
}

std::string formatFap(const Clip& clip) {
  requireWritable(clip);
  std::string out = oneToken(clip.version, "2.1");
  if (out.front() == '#') out.front() = '_';  // a header line starting with '#' is a comment
  out += ' ' + oneToken(clip.name, "facemote") + ' ';
  appendShortest(out, clip.fps);
  out += ' ' + std::to_string(clip.frames) + '\n';
  appendFrames(out, clip);
  return out;
}

void writeFap(const Clip& clip, const std::string& path) {
  writeFileAtomic(path, formatFap(clip));
}

}  // namespace facemote
