#include "core_cpu/fap_table.h"

#include <algorithm>
#include <stdexcept>

namespace facemote {
namespace {

// Columns: number, name, group, unit, bidirectional, side, mirror partner, affected, primary index.
// Affected: all low-level FAPs but tongue (43-47), nose (61-64), ears (65-68) and pupils (29-30);
// see docs/algorithm.md for why this is 51 and not the paper's 47.
constexpr std::array<FapInfo, kFapCount> kTable{{
    {1, "viseme", 1, FapUnit::kNone, false, Side::kCentre, 1, false, -1},
    {2, "expression", 1, FapUnit::kNone, false, Side::kCentre, 2, false, -1},
    {3, "open_jaw", 2, FapUnit::kMNS, false, Side::kCentre, 3, true, 0},
    {4, "lower_t_midlip", 2, FapUnit::kMNS, true, Side::kCentre, 4, true, 1},
    {5, "raise_b_midlip", 2, FapUnit::kMNS, true, Side::kCentre, 5, true, 2},
    {6, "stretch_l_cornerlip", 2, FapUnit::kMW, true, Side::kLeft, 7, true, 3},
    {7, "stretch_r_cornerlip", 2, FapUnit::kMW, true, Side::kRight, 6, true, -1},
    {8, "lower_t_lip_lm", 2, FapUnit::kMNS, true, Side::kLeft, 9, true, -1},
    {9, "lower_t_lip_rm", 2, FapUnit::kMNS, true, Side::kRight, 8, true, -1},
    {10, "raise_b_lip_lm", 2, FapUnit::kMNS, true, Side::kLeft, 11, true, -1},
    {11, "raise_b_lip_rm", 2, FapUnit::kMNS, true, Side::kRight, 10, true, -1},
    {12, "raise_l_cornerlip", 2, FapUnit::kMNS, true, Side::kLeft, 13, true, 4},
    {13, "raise_r_cornerlip", 2, FapUnit::kMNS, true, Side::kRight, 12, true, -1},
    {14, "thrust_jaw", 2, FapUnit::kMNS, false, Side::kCentre, 14, true, -1},
    {15, "shift_jaw", 2, FapUnit::kMW, true, Side::kCentre, 15, true, -1},
    {16, "push_b_lip", 2, FapUnit::kMNS, true, Side::kCentre, 16, true, -1},
    {17, "push_t_lip", 2, FapUnit::kMNS, true, Side::kCentre, 17, true, -1},
    {18, "depress_chin", 2, FapUnit::kMNS, true, Side::kCentre, 18, true, -1},
    {19, "close_t_l_eyelid", 3, FapUnit::kIRISD, true, Side::kLeft, 20, true, 5},
    {20, "close_t_r_eyelid", 3, FapUnit::kIRISD, true, Side::kRight, 19, true, -1},
    {21, "close_b_l_eyelid", 3, FapUnit::kIRISD, true, Side::kLeft, 22, true, -1},
    {22, "close_b_r_eyelid", 3, FapUnit::kIRISD, true, Side::kRight, 21, true, -1},
    {23, "yaw_l_eyeball", 3, FapUnit::kAU, true, Side::kLeft, 24, true, -1},
    {24, "yaw_r_eyeball", 3, FapUnit::kAU, true, Side::kRight, 23, true, -1},
    {25, "pitch_l_eyeball", 3, FapUnit::kAU, true, Side::kLeft, 26, true, -1},
    {26, "pitch_r_eyeball", 3, FapUnit::kAU, true, Side::kRight, 25, true, -1},
    {27, "thrust_l_eyeball", 3, FapUnit::kES, true, Side::kLeft, 28, true, -1},
    {28, "thrust_r_eyeball", 3, FapUnit::kES, true, Side::kRight, 27, true, -1},
    {29, "dilate_l_pupil", 3, FapUnit::kIRISD, true, Side::kLeft, 30, false, -1},
    {30, "dilate_r_pupil", 3, FapUnit::kIRISD, true, Side::kRight, 29, false, -1},
    {31, "raise_l_i_eyebrow", 4, FapUnit::kENS, true, Side::kLeft, 32, true, 6},
    {32, "raise_r_i_eyebrow", 4, FapUnit::kENS, true, Side::kRight, 31, true, -1},
    {33, "raise_l_m_eyebrow", 4, FapUnit::kENS, true, Side::kLeft, 34, true, -1},
    {34, "raise_r_m_eyebrow", 4, FapUnit::kENS, true, Side::kRight, 33, true, -1},
    {35, "raise_l_o_eyebrow", 4, FapUnit::kENS, true, Side::kLeft, 36, true, -1},
    {36, "raise_r_o_eyebrow", 4, FapUnit::kENS, true, Side::kRight, 35, true, -1},
    {37, "squeeze_l_eyebrow", 4, FapUnit::kES, true, Side::kLeft, 38, true, 7},
    {38, "squeeze_r_eyebrow", 4, FapUnit::kES, true, Side::kRight, 37, true, -1},
    {39, "puff_l_cheek", 5, FapUnit::kES, true, Side::kLeft, 40, true, -1},
    {40, "puff_r_cheek", 5, FapUnit::kES, true, Side::kRight, 39, true, -1},
    {41, "lift_l_cheek", 5, FapUnit::kENS, false, Side::kLeft, 42, true, -1},
    {42, "lift_r_cheek", 5, FapUnit::kENS, false, Side::kRight, 41, true, -1},
    {43, "shift_tongue_tip", 6, FapUnit::kMW, true, Side::kCentre, 43, false, -1},
    {44, "raise_tongue_tip", 6, FapUnit::kMNS, true, Side::kCentre, 44, false, -1},
    {45, "thrust_tongue_tip", 6, FapUnit::kMW, true, Side::kCentre, 45, false, -1},
    {46, "raise_tongue", 6, FapUnit::kMNS, true, Side::kCentre, 46, false, -1},
    {47, "tongue_roll", 6, FapUnit::kAU, false, Side::kCentre, 47, false, -1},
    {48, "head_pitch", 7, FapUnit::kAU, true, Side::kCentre, 48, true, -1},
    {49, "head_yaw", 7, FapUnit::kAU, true, Side::kCentre, 49, true, -1},
    {50, "head_roll", 7, FapUnit::kAU, true, Side::kCentre, 50, true, -1},
    {51, "lower_t_midlip_o", 8, FapUnit::kMNS, true, Side::kCentre, 51, true, -1},
    {52, "raise_b_midlip_o", 8, FapUnit::kMNS, true, Side::kCentre, 52, true, -1},
    {53, "stretch_l_cornerlip_o", 8, FapUnit::kMW, true, Side::kLeft, 54, true, -1},
    {54, "stretch_r_cornerlip_o", 8, FapUnit::kMW, true, Side::kRight, 53, true, -1},
    {55, "lower_t_lip_lm_o", 8, FapUnit::kMNS, true, Side::kLeft, 56, true, -1},
    {56, "lower_t_lip_rm_o", 8, FapUnit::kMNS, true, Side::kRight, 55, true, -1},
    {57, "raise_b_lip_lm_o", 8, FapUnit::kMNS, true, Side::kLeft, 58, true, -1},
    {58, "raise_b_lip_rm_o", 8, FapUnit::kMNS, true, Side::kRight, 57, true, -1},
    {59, "raise_l_cornerlip_o", 8, FapUnit::kMNS, true, Side::kLeft, 60, true, -1},
    {60, "raise_r_cornerlip_o", 8, FapUnit::kMNS, true, Side::kRight, 59, true, -1},
    {61, "stretch_l_nose", 9, FapUnit::kENS, true, Side::kLeft, 62, false, -1},
    {62, "stretch_r_nose", 9, FapUnit::kENS, true, Side::kRight, 61, false, -1},
    {63, "raise_nose", 9, FapUnit::kENS, true, Side::kCentre, 63, false, -1},
    {64, "bend_nose", 9, FapUnit::kENS, true, Side::kCentre, 64, false, -1},
    {65, "raise_l_ear", 10, FapUnit::kENS, true, Side::kLeft, 66, false, -1},
    {66, "raise_r_ear", 10, FapUnit::kENS, true, Side::kRight, 65, false, -1},
    {67, "pull_l_ear", 10, FapUnit::kENS, true, Side::kLeft, 68, false, -1},
    {68, "pull_r_ear", 10, FapUnit::kENS, true, Side::kRight, 67, false, -1},
}};

}  // namespace

const std::array<FapInfo, kFapCount>& fapTable() {
  return kTable;
}

const std::vector<int>& affectedFaps() {
  static const std::vector<int> kFaps = [] {
    std::vector<int> faps;
    for (const FapInfo& info : kTable)
      if (info.affected) faps.push_back(info.number);
    return faps;
  }();
  return kFaps;
}

const FapInfo& fapInfo(int number) {
  if (number < 1 || number > kFapCount) throw std::out_of_range("FAP number out of range");
  return kTable[number - 1];
}

std::optional<int> fapByName(std::string_view name) {
  auto it =
      std::find_if(kTable.begin(), kTable.end(), [&](const FapInfo& f) { return f.name == name; });
  if (it == kTable.end()) return std::nullopt;
  return it->number;
}

int primaryFap(int index) {
  static constexpr std::array<int, kPrimaryCount> kPrimaries{3, 4, 5, 6, 12, 19, 31, 37};
  return kPrimaries.at(index);
}

std::string_view unitName(FapUnit unit) {
  switch (unit) {
    case FapUnit::kNone:
      return "none";
    case FapUnit::kMNS:
      return "MNS";
    case FapUnit::kMW:
      return "MW";
    case FapUnit::kES:
      return "ES";
    case FapUnit::kENS:
      return "ENS";
    case FapUnit::kIRISD:
      return "IRISD";
    case FapUnit::kAU:
      return "AU";
  }
  return "?";
}

}  // namespace facemote
