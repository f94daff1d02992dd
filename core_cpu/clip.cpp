#include "clip.h"

#include <cstdio>

namespace facemote {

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
  for (int fap = 3; fap <= kFapCount; ++fap) {
    float held = 0.0f;
    for (int f = 0; f < clip.frames; ++f) {
      if (clip.masked(f, fap)) {
        held = clip.value(f, fap);
      } else {
        clip.value(f, fap) = held;
      }
    }
  }
}

}  // namespace facemote
