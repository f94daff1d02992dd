#pragma once
// The 68 MPEG-4 Facial Animation Parameters (ISO/IEC 14496-2, Annex C, Table C-1) and the two
// sets FacEMOTE needs: the FAPs the Effort modifiers act on, and the paper's 8 primary FAPs.
#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace facemote {

inline constexpr int kFapCount = 68;
inline constexpr int kPrimaryCount = 8;

// Face Animation Parameter Units; kNone for the two high-level FAPs.
enum class FapUnit { kNone, kMNS, kMW, kES, kENS, kIRISD, kAU };
enum class Side { kCentre, kLeft, kRight };

struct FapInfo {
  int number;             // 1..68
  std::string_view name;  // as in the standard, e.g. "raise_l_cornerlip"
  int group;              // 1..10
  FapUnit unit;
  bool bidirectional;
  Side side;
  int mirror;     // number of the left/right partner; the FAP itself for centre FAPs
  bool affected;  // the Effort modifiers act on it (docs/algorithm.md, "Affected FAPs")
  int primary;    // 0..7: index among the paper's primary FAPs; -1 if not primary
};

// Row for FAP `number` (1..68).
const FapInfo& fapInfo(int number);
// All rows, index = number - 1.
const std::array<FapInfo, kFapCount>& fapTable();
// The FAPs the modifier changes (FapInfo::affected), ascending: the columns of a job's outputs.
const std::vector<int>& affectedFaps();
// Number of the FAP called `name`, if there is one.
std::optional<int> fapByName(std::string_view name);
// FAP number of the i-th primary FAP (0..7), in the paper's order.
int primaryFap(int index);
// Unit's name as written in the standard ("MNS", ...).
std::string_view unitName(FapUnit unit);

}  // namespace facemote
