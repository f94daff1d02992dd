#pragma once
// `--fps F`: a clip resampled to another frame rate before it is modified (docs/fap-format.md,
// "Resampling"), so a corpus of 25, 30 and 29.97 fps clips becomes one rate.
#include <cstddef>
#include <string>

#include "core_cpu/clip.h"

namespace facemote {

// The most frames a resampled clip may have: about what the largest file the reader reads holds
// (1 GiB at ~140 bytes a frame), so --fps cannot make a clip larger than any input can be.
inline constexpr std::size_t kMaxResampledFrames = 8'000'000;

// `clip` at `fps` over the same time span: frame j is at t = j / fps, for every t up to the
// input's last frame time (the last frame may end a fraction of a frame earlier). Each low-level
// value is linearly interpolated between the two input frames around t, from the held values (so
// a masked-out stretch stays the value a holding player shows); a FAP is masked in at j when
// either of those frames that weighs in masks it in, or when its value differs from the last
// masked-in output value (so a holding player shows the interpolated input); FAP 1/2 masks and
// fields come from the nearest input frame (they are selections, not amounts). The same fps returns
// the clip. Throws InputError, naming `source`, for an fps outside [kMinFps, kMaxFps] or more than
// kMaxResampledFrames frames.
Clip resampleClip(const Clip& clip, double fps, const std::string& source);

}  // namespace facemote
