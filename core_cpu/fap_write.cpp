// Writing the portable FAP dialect (docs/fap-format.md): what every reader in the wild accepts.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core_cpu/fap_io.h"

namespace facemote {
namespace {

bool isSpace(char c) {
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
      out += isSpace(s[i]) || c < 0x20 || c == 0x7f ? '_' : s[i];
    }
  }
  return out.empty() ? std::string(fallback) : out;
}

void appendShortest(std::string& out, double value) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, end);
}

// Rounded half away from zero, written as an integer ("-0" never appears).
void appendRounded(std::string& out, float value, int frame, int fap) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("formatFap: frame " + std::to_string(frame) + " FAP " +
                                std::to_string(fap) + " is not finite");
  }
  const double rounded = fapFileValue(value);
  char buf[64];
  // An integer prints the same digits as the fixed-point double, several times faster.
  const auto [end, ec] =
      std::abs(rounded) < 1e18
          ? std::to_chars(buf, buf + sizeof buf, static_cast<std::int64_t>(rounded))
          : std::to_chars(buf, buf + sizeof buf, rounded, std::chars_format::fixed, 0);
  out.append(buf, end);
}

void appendInteger(std::string& out, int value) {
  char buf[16];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, end);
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

void appendFrame(std::string& out, const Clip& clip, int f) {
  for (int fap = 1; fap <= kFapCount; ++fap) {
    out += clip.masked(f, fap) ? '1' : '0';
    out += fap < kFapCount ? ' ' : '\n';
  }
  appendInteger(out, f);
  const VisemeFields viseme = clip.viseme(f);
  const ExpressionFields expression = clip.expression(f);
  for (int fap = 1; fap <= kFapCount; ++fap) {
    if (!clip.masked(f, fap)) continue;
    const float* fields = fap == 1   ? viseme.data()
                          : fap == 2 ? expression.data()
                                     : &clip.values[Clip::index(f, fap)];
    for (int field = 0; field < fapFieldCount(fap); ++field) {
      out += ' ';
      appendRounded(out, fields[field], f, fap);
    }
  }
  out += '\n';
}

}  // namespace

float fapFileValue(float value) {
  if (!std::isfinite(value)) throw std::invalid_argument("fapFileValue: value is not finite");
  return static_cast<float>(std::round(static_cast<double>(value)) + 0.0);
}

std::string formatFap(const Clip& clip) {
  requireWritable(clip);
  std::string out = oneToken(clip.version, "2.1");
  if (out.front() == '#') out.front() = '_';  // a header line starting with '#' is a comment
  out += ' ' + oneToken(clip.name, "facemote") + ' ';
  appendShortest(out, clip.fps);
  out += ' ' + std::to_string(clip.frames) + '\n';
  out.reserve(out.size() + static_cast<size_t>(clip.frames) * (2 * kFapCount + 256));
  for (int f = 0; f < clip.frames; ++f) appendFrame(out, clip, f);
  return out;
}

void writeFap(const Clip& clip, const std::string& path) {
  writeFileAtomic(path, formatFap(clip));
}

}  // namespace facemote
