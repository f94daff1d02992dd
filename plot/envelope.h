#pragma once
// The envelope of many clips' channel over time (`facemote plot --envelope`): per time bin, the
// smallest, largest and mean masked-in value over every clip.
#include <cstddef>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

// One time bin: [start, start + width) seconds; `count` values fell in it (0: a gap).
struct EnvelopeBin {
  double start = 0;
  double lo = 0, hi = 0, mean = 0;
  std::size_t count = 0;
};

// `bins` equal bins over [0, end] seconds, each holding every masked-in value of `fap` whose
// frame time (frame / fps) falls in it, over all `clips`. Every value is counted once, so the
// band is exact at the plot's resolution whatever the clips' rates; the work is the frames.
std::vector<EnvelopeBin> envelopeBins(const std::vector<const Clip*>& clips, int fap, double end,
                                      std::size_t bins);

}  // namespace facemote
