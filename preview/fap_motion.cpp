#include "preview/fap_motion.h"

#include <stdexcept>

namespace facemote::preview {
namespace {

using D = Direction;
using K = MotionKind;

// ISO/IEC 14496-2 Annex C, Table C-1: FAP, feature point, positive motion. The kind follows from
// the unit (AU: a rotation) and the group (1: high level, 6: tongue).
constexpr std::array<FapMotion, kFapCount> kMotions{{
    {1, "", D::kNone, K::kUnsupported},
    {2, "", D::kNone, K::kUnsupported},
    {3, "2.1", D::kDown, K::kTranslate},
    {4, "2.2", D::kDown, K::kTranslate},
    {5, "2.3", D::kUp, K::kTranslate},
    {6, "2.4", D::kLeft, K::kTranslate},
    {7, "2.5", D::kRight, K::kTranslate},
    {8, "2.6", D::kDown, K::kTranslate},
    {9, "2.7", D::kDown, K::kTranslate},
    {10, "2.8", D::kUp, K::kTranslate},
    {11, "2.9", D::kUp, K::kTranslate},
    {12, "2.4", D::kUp, K::kTranslate},
    {13, "2.5", D::kUp, K::kTranslate},
    {14, "2.1", D::kForward, K::kTranslate},
    {15, "2.1", D::kRight, K::kTranslate},
    {16, "2.3", D::kForward, K::kTranslate},
    {17, "2.2", D::kForward, K::kTranslate},
    {18, "2.10", D::kUp, K::kTranslate},
    {19, "3.1", D::kDown, K::kTranslate},
    {20, "3.2", D::kDown, K::kTranslate},
    {21, "3.3", D::kUp, K::kTranslate},
    {22, "3.4", D::kUp, K::kTranslate},
    {23, "3.5", D::kLeft, K::kEyeYaw},
    {24, "3.6", D::kLeft, K::kEyeYaw},
    {25, "3.5", D::kDown, K::kEyePitch},
    {26, "3.6", D::kDown, K::kEyePitch},
    {27, "3.5", D::kForward, K::kTranslate},
    {28, "3.6", D::kForward, K::kTranslate},
    {29, "3.5", D::kGrowing, K::kPupil},
    {30, "3.6", D::kGrowing, K::kPupil},
    {31, "4.1", D::kUp, K::kTranslate},
    {32, "4.2", D::kUp, K::kTranslate},
    {33, "4.3", D::kUp, K::kTranslate},
    {34, "4.4", D::kUp, K::kTranslate},
    {35, "4.5", D::kUp, K::kTranslate},
    {36, "4.6", D::kUp, K::kTranslate},
    {37, "4.1", D::kRight, K::kTranslate},
    {38, "4.2", D::kLeft, K::kTranslate},
    {39, "5.1", D::kLeft, K::kTranslate},
    {40, "5.2", D::kRight, K::kTranslate},
    {41, "5.3", D::kUp, K::kTranslate},
    {42, "5.4", D::kUp, K::kTranslate},
    {43, "6.1", D::kRight, K::kUnsupported},
    {44, "6.1", D::kUp, K::kUnsupported},
    {45, "6.1", D::kForward, K::kUnsupported},
    {46, "6.2", D::kUp, K::kUnsupported},
    {47, "6.3", D::kConcaveUpward, K::kUnsupported},
    {48, "7.1", D::kDown, K::kHeadPitch},
    {49, "7.1", D::kLeft, K::kHeadYaw},
    {50, "7.1", D::kRight, K::kHeadRoll},
    {51, "8.1", D::kDown, K::kTranslate},
    {52, "8.2", D::kUp, K::kTranslate},
    {53, "8.3", D::kLeft, K::kTranslate},
    {54, "8.4", D::kRight, K::kTranslate},
    {55, "8.5", D::kDown, K::kTranslate},
    {56, "8.6", D::kDown, K::kTranslate},
    {57, "8.7", D::kUp, K::kTranslate},
    {58, "8.8", D::kUp, K::kTranslate},
    {59, "8.3", D::kUp, K::kTranslate},
    {60, "8.4", D::kUp, K::kTranslate},
    {61, "9.1", D::kLeft, K::kTranslate},
    {62, "9.2", D::kRight, K::kTranslate},
    {63, "9.3", D::kUp, K::kTranslate},
    {64, "9.3", D::kRight, K::kTranslate},
    {65, "10.1", D::kUp, K::kTranslate},
    {66, "10.2", D::kUp, K::kTranslate},
    {67, "10.3", D::kLeft, K::kTranslate},
    {68, "10.4", D::kRight, K::kTranslate},
}};

}  // namespace

const std::array<FapMotion, kFapCount>& fapMotions() {
  return kMotions;
}

const FapMotion& fapMotion(int fap) {
  if (fap < 1 || fap > kFapCount) throw std::out_of_range("FAP number out of range");
  return kMotions[fap - 1];
}

std::array<double, 3> directionVector(Direction direction) {
  switch (direction) {
    case D::kLeft:
      return {1, 0, 0};
    case D::kRight:
      return {-1, 0, 0};
    case D::kUp:
      return {0, 1, 0};
    case D::kDown:
      return {0, -1, 0};
    case D::kForward:
      return {0, 0, 1};
    default:
      return {0, 0, 0};
  }
}

std::string_view directionName(Direction direction) {
  switch (direction) {
    case D::kNone:
      return "-";
    case D::kLeft:
      return "left";
    case D::kRight:
      return "right";
    case D::kUp:
      return "up";
    case D::kDown:
      return "down";
    case D::kForward:
      return "forward";
    case D::kGrowing:
      return "growing";
    case D::kConcaveUpward:
      return "concave upward";
  }
  return "?";
}

}  // namespace facemote::preview
