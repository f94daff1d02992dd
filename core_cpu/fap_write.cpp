// Writing the portable FAP dialect (docs/fap-format.md): what every reader in the wild accepts.
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core_cpu/fap_io.h"

namespace facemote {
namespace {

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// Replaces whitespace and control bytes so the token reads back as one token.
std::string oneToken(std::string_view s, std::string_view fallback) {
  std::string out(s.empty() ? fallback : s);
  for (char& c : out) {
    if (isSpace(c) || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
  }
  return out;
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
  double rounded = std::round(static_cast<double>(value)) + 0.0;
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, rounded, std::chars_format::fixed, 0);
  out.append(buf, end);
}

void requireWritable(const Clip& clip) {
  auto frames = static_cast<size_t>(clip.frames);
  if (clip.frames < 0 || clip.values.size() != frames * kFapCount ||
      clip.mask.size() != frames * kFapCount || clip.viseme.size() != frames ||
      clip.expression.size() != frames) {
    throw std::invalid_argument("formatFap: clip arrays do not match its frame count");
  }
  if (!std::isfinite(clip.fps) || clip.fps <= 0) {
    throw std::invalid_argument("formatFap: fps must be finite and > 0");
  }
}

void appendFrame(std::string& out, const Clip& clip, int f) {
  for (int fap = 1; fap <= kFapCount; ++fap) {
    out += clip.masked(f, fap) ? '1' : '0';
    out += fap < kFapCount ? ' ' : '\n';
  }
  out += std::to_string(f);
  for (int fap = 1; fap <= kFapCount; ++fap) {
    if (!clip.masked(f, fap)) continue;
    const float* fields = fap == 1   ? clip.viseme[f].data()
                          : fap == 2 ? clip.expression[f].data()
                                     : &clip.values[Clip::index(f, fap)];
    for (int field = 0; field < fapFieldCount(fap); ++field) {
      out += ' ';
      appendRounded(out, fields[field], f, fap);
    }
  }
  out += '\n';
}

}  // namespace

std::string formatFap(const Clip& clip) {
  requireWritable(clip);
  std::string out = oneToken(clip.version, "2.1") + ' ' + oneToken(clip.name, "facemote") + ' ';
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
