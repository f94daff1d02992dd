#include "core_cpu/clip.h"

#include <cstdio>

namespace facemote {

void BitArray::resize(std::size_t n) {
  if (n < size_ && n % 64 != 0)
    words_[n / 64] &= (std::uint64_t{1} << (n % 64)) - 1;  // bits past n
  words_.resize((n + 63) / 64, 0);
  size_ = n;
}

void Clip::resize(int n) {
  frames = n;
  values.resize(static_cast<size_t>(n) * kFapCount, 0.0f);
  mask.resize(static_cast<size_t>(n) * kFapCount);
  visemes.truncate(n);
  expressions.truncate(n);
}

void Clip::reserve(int n) {
  values.reserve(static_cast<size_t>(n) * kFapCount);
  mask.reserve(static_cast<size_t>(n) * kFapCount);
}

std::string acceptedFpsText() {
  char text[48];
  std::snprintf(text, sizeof text, "from %g to %g", kMinFps, kMaxFps);
  return text;
}

std::string refusedFpsText(double fps) {
  char text[32];
  std::snprintf(text, sizeof text, "fps %g", fps);
  return text + (" is not " + acceptedFpsText() + " (docs/fap-format.md)");
}

void holdMaskedOut(Clip& clip) {
  std::array<float, kFapCount> held{};  // frame by frame: each row of the clip is walked once
  for (int f = 0; f < clip.frames; ++f) {
    for (int fap = 3; fap <= kFapCount; ++fap) {
      if (clip.masked(f, fap)) {
        held[fap - 1] = clip.value(f, fap);
      } else {
        clip.value(f, fap) = held[fap - 1];
      }
    }
  }
}

}  // namespace facemote
