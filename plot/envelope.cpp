#include "plot/envelope.h"

#include <algorithm>
#include <cmath>

namespace facemote {

std::vector<EnvelopeBin> envelopeBins(const std::vector<const Clip*>& clips, int fap, double end,
                                      std::size_t bins) {
  bins = std::max<std::size_t>(bins, 1);
  const double width = end > 0 ? end / static_cast<double>(bins) : 1.0;
  std::vector<EnvelopeBin> out(bins);
  for (std::size_t b = 0; b < bins; ++b) out[b].start = static_cast<double>(b) * width;
  std::vector<double> sums(bins, 0.0);
  for (const Clip* clip : clips) {
    for (int f = 0; f < clip->frames; ++f) {
      if (!clip->masked(f, fap)) continue;
      const double t = f / clip->fps;
      const auto b = std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, t / width)));
      const double v = clip->value(f, fap);
      EnvelopeBin& bin = out[b];
      bin.lo = bin.count == 0 ? v : std::min(bin.lo, v);
      bin.hi = bin.count == 0 ? v : std::max(bin.hi, v);
      sums[b] += v;
      ++bin.count;
    }
  }
  for (std::size_t b = 0; b < bins; ++b)
    if (out[b].count > 0) out[b].mean = sums[b] / static_cast<double>(out[b].count);
  return out;
}

}  // namespace facemote
