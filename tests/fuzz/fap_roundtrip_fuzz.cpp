// libFuzzer target: whatever parseFap accepts, formatFap writes so that parseFap reads the same
// clip back (docs/fap-format.md, "Dialect written"): the same version, the name with whitespace
// as '_', fps, frames and masks, values and FAP 1/2 fields rounded half away from zero; and
// writing the clip read back gives the same text. Anything else parseFap throws than an
// InputError, and any broken property, aborts: libFuzzer keeps the input (docs/fuzzing.md).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"

namespace {

using namespace facemote;

[[noreturn]] void fail(const std::string& what, int frame = -1, int fap = 0) {
  std::fprintf(stderr, "round trip broken: %s (frame %d, FAP %d)\n", what.c_str(), frame, fap);
  std::abort();
}

// The writer's rounding, as documented: half away from zero, in double, to a float.
float written(float value) {
  return static_cast<float>(std::round(static_cast<double>(value)));
}

// The name as the writer writes it: each whitespace byte as '_' (the reader's names hold no
// other control byte and no byte-order mark, and are never empty).
std::string writtenName(std::string name) {
  for (char& c : name) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') c = '_';
  }
  return name;
}

template <typename Fields>
void requireFieldsRounded(const Fields& read, const Fields& reread, int frame, int fap) {
  for (std::size_t i = 0; i < read.size(); ++i) {
    if (reread[i] != written(read[i])) fail("FAP 1/2 field " + std::to_string(i), frame, fap);
  }
}

void requireSameClip(const Clip& read, const Clip& reread) {
  if (reread.version != read.version) fail("version");
  if (reread.name != writtenName(read.name)) fail("name");
  if (reread.fps != read.fps) fail("fps");  // shortest round-trip form: exact
  if (reread.frames != read.frames) fail("frame count");
  if (!(reread.mask == read.mask)) fail("mask");
  for (int f = 0; f < read.frames; ++f) {
    for (int fap = 3; fap <= kFapCount; ++fap) {
      if (reread.value(f, fap) != written(read.value(f, fap))) fail("value", f, fap);
    }
    requireFieldsRounded(read.viseme(f), reread.viseme(f), f, 1);
    requireFieldsRounded(read.expression(f), reread.expression(f), f, 2);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Clip read;
  try {
    read = parseFap(text, "input");
  } catch (const InputError&) {
    return 0;  // refused with a message: what the reader must do with bad input
  }
  const std::string text1 = formatFap(read);
  Clip reread;
  try {
    reread = parseFap(text1, "written");
  } catch (const InputError& e) {
    fail(std::string("the written text does not read back: ") + e.what());
  }
  requireSameClip(read, reread);
  if (formatFap(reread) != text1) fail("writing the clip read back changed the text");
  return 0;
}
