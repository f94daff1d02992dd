#pragma once
// The dialects facemote writes for the players it knows (`--dialect`, docs/fap-format.md,
// "Dialects written"): what each one reads differently from the standard, and the clip each one
// is given so that it reads it as meant.
#include <string>
#include <string_view>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

// kStandard (no --dialect): MPEG-4 as written today, with a warning when a known player would
// misread it. kMpeg4: the same, silently. kXface: fps must be an integer (Xface stores it as
// one). kGreta: FAP 1 and 2 written masked out (Greta reads one value for each) and fps 25 (Greta
// plays every file at 25).
enum class WriteDialect { kStandard, kMpeg4, kXface, kGreta };

// "mpeg4", "xface", "greta"; throws InputError naming `option` otherwise.
WriteDialect parseWriteDialect(std::string_view text, std::string_view option);

// One thing a known player would misread; `kind` tells the same misreading of other clips apart
// from a different one, so a command says each once.
struct Misreading {
  enum Kind { kGretaHighLevel, kXfaceFractionalFps, kGretaFps } kind;
  std::string text;  // "Greta reads one value for FAP 1 (viseme) and FAP 2 ..."
};
// What the known players would misread in `clip` written as the standard; empty when nothing.
std::vector<Misreading> misreadings(const Clip& clip);

// Throws InputError, naming `source`, when `dialect` cannot carry `clip`: a fractional fps for
// Xface, an fps other than 25 for Greta (resample with --fps). Commands check their inputs before
// any work: an output has its input's fps.
void checkDialect(const Clip& clip, WriteDialect dialect, const std::string& source);
// `clip` as `dialect` writes it (after checkDialect): for kGreta FAP 1 and 2 are masked out (their
// fields dropped).
Clip clipForDialect(const Clip& clip, WriteDialect dialect, const std::string& source);

}  // namespace facemote
