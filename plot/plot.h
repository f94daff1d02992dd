#pragma once
// FAP channels over time, one panel per FAP and one curve per clip, as in the FacEMOTE paper's
// Color Plate 1; SVG or PNG through cairo.
#include <cstddef>
#include <string>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

// One curve per panel: `clip` (not owned) drawn and named `label` in the legend.
struct PlotSeries {
  std::string label;
  const Clip* clip;
};

// How the clips are drawn: a curve each (and a legend entry each), or, for many clips, their
// envelope: the min-max band of every clip's masked-in values over time with their mean, two
// legend entries whatever the number of clips.
enum class PlotStyle { kCurves, kEnvelope };
// Above this many clips `facemote plot` draws the envelope unless told otherwise: more curves
// than colours cannot be told apart, and their legend would fill the page.
inline constexpr std::size_t kMaxAutoCurves = 10;

// Writes the plot to `outPath`, format by extension (.svg or .png), atomically: the file appears
// whole or not at all. Curves are drawn only where the FAP is masked in (a gap elsewhere), since
// that is what a player shows. Throws InputError for an unknown extension, no series, no FAPs, or
// a FAP that is not a low-level one (3..68).
void plotChannels(const std::vector<PlotSeries>& series, const std::vector<int>& faps,
                  const std::string& outPath, const std::string& title,
                  PlotStyle style = PlotStyle::kCurves);

// "open_jaw,raise_l_cornerlip" (names or numbers) to FAP numbers. Throws InputError naming an
// unknown entry and saying how to find names.
std::vector<int> parseFapList(const std::string& list);

}  // namespace facemote
