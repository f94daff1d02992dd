#pragma once
// How two clips differ (`facemote compare A.fap B.fap`): per FAP the largest and mean difference
// of the values a player shows (masked-out frames hold, as every Clip does), the frames where they
// differ, and where the masks or the FAP 1/2 fields differ.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

// Frame spans listed per FAP; the rest are counted, not listed, so the report stays short.
inline constexpr std::size_t kMaxListedSpans = 8;

// One FAP that differs between the clips, over the frames both have.
struct FapDifference {
  int fap = 0;
  double maxDiff = 0;   // the largest |a - b|
  int maxFrame = 0;     // where it is
  double meanDiff = 0;  // mean |a - b| over every compared frame
  int valueFrames = 0;  // frames where the values differ
  int maskFrames = 0;   // frames where one clip masks it in and the other does not
  std::vector<std::pair<int, int>> spans;  // first..last frames that differ, the first few
  std::size_t moreSpans = 0;               // spans not listed
};

struct ClipDifference {
  int framesA = 0, framesB = 0;  // frames compared: the smaller count
  double fpsA = 0, fpsB = 0;
  int fieldFrames = 0;              // frames where FAP 1 or 2's mask or fields differ
  std::vector<FapDifference> faps;  // in FAP order, only those that differ
  bool same() const {
    return framesA == framesB && fpsA == fpsB && fieldFrames == 0 && faps.empty();
  }
};

ClipDifference compareClipValues(const Clip& a, const Clip& b);
// The report `facemote compare` prints: one line for the clips, one a differing FAP.
std::string formatDifference(const ClipDifference& d, const std::string& nameA,
                             const std::string& nameB);

}  // namespace facemote
