#include "core_cpu/clip.h"

namespace facemote {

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
