#pragma once
// The project's own default clips: a small deterministic generator of plausible FAP animation
// (blinks, brow raises and frowns, smiles, syllable-rate speech, head and eye motion) in the value
// ranges of the real Xface clips. The same seed gives the same clip on every platform and library;
// docs/data.md describes what it makes.
#include <cstdint>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

struct SynthOptions {
  uint64_t seed = 1;
  int frames = 250;
  double fps = 25.0;
  bool symmetric = true;  // left and right partner FAPs exactly equal on every frame
};

// One clip. Values are integers (a written file reads back exactly); masks are set for the animated
// FAPs, and eyelids are masked in only during blinks in about half the clips, as in the real files.
// Throws InputError for frames < 1 or fps outside [kMinFps, kMaxFps].
Clip synthesizeClip(const SynthOptions& options);

// `count` clips at 25 fps, named synth_000_sym_s<seed> ...: clip i uses a seed derived from (seed,
// i), and even-numbered clips are symmetric, odd ones are not.
std::vector<Clip> synthesizeCorpus(int count, uint64_t seed, int frames = 250);

}  // namespace facemote
