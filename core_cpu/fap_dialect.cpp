#include "core_cpu/fap_dialect.h"

#include <cmath>

#include "core_cpu/error.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

constexpr double kGretaFps = 25;

bool anyHighLevel(const Clip& clip) {
  for (int f = 0; f < clip.frames; ++f)
    if (clip.masked(f, 1) || clip.masked(f, 2)) return true;
  return false;
}

}  // namespace

WriteDialect parseWriteDialect(std::string_view text, std::string_view option) {
  if (text == "mpeg4") return WriteDialect::kMpeg4;
  if (text == "xface") return WriteDialect::kXface;
  if (text == "greta") return WriteDialect::kGreta;
  throw InputError(std::string(option) + ": expected mpeg4, xface or greta, got '" +
                   std::string(text) + "'");
}

std::vector<Misreading> misreadings(const Clip& clip) {
  std::vector<Misreading> found;
  if (anyHighLevel(clip)) {
    found.push_back(
        {Misreading::kGretaHighLevel,
         "Greta reads one value for FAP 1 (viseme) and FAP 2 (expression), not their 4 and 6 "
         "fields, and shifts the rest of those frames (--dialect greta drops them)"});
  }
  if (clip.fps != std::floor(clip.fps)) {
    found.push_back({Misreading::kXfaceFractionalFps,
                     "Xface stores fps as an integer and plays " + numberText(clip.fps) +
                         " fps at " + numberText(std::floor(clip.fps)) +
                         " (resample with --fps, or --dialect mpeg4 to keep it)"});
  }
  if (clip.fps != kGretaFps) {
    found.push_back({Misreading::kGretaFps, "Greta plays every file at 25 fps, this one is " +
                                                numberText(clip.fps) +
                                                " (resample with --fps 25 --dialect greta)"});
  }
  return found;
}

void checkDialect(const Clip& clip, WriteDialect dialect, const std::string& source) {
  if (dialect == WriteDialect::kXface && clip.fps != std::floor(clip.fps)) {
    throw InputError(source, 0,
                     "--dialect xface: fps " + numberText(clip.fps) +
                         " is not an integer, and Xface stores fps as one; resample with --fps");
  }
  if (dialect == WriteDialect::kGreta && clip.fps != kGretaFps) {
    throw InputError(source, 0,
                     "--dialect greta: fps " + numberText(clip.fps) +
                         ", but Greta plays every file at 25; resample with --fps 25");
  }
}

Clip clipForDialect(const Clip& clip, WriteDialect dialect, const std::string& source) {
  checkDialect(clip, dialect, source);
  if (dialect != WriteDialect::kGreta) return clip;
  Clip greta = clip;
  for (int f = 0; f < greta.frames; ++f) {
    greta.setMasked(f, 1, false);
    greta.setMasked(f, 2, false);
    greta.setViseme(f, {});
    greta.setExpression(f, {});
  }
  return greta;
}

}  // namespace facemote
