#pragma once
// What each low-level FAP moves, as ISO/IEC 14496-2 (Annex C, the FAP table) defines it: the
// feature point, the direction of positive motion and the kind of motion. Units and uni- or
// bidirectionality are core_cpu/fap_table.h's. docs/preview.md lists the whole table.
#include <array>
#include <string_view>

#include "core_cpu/fap_table.h"

namespace facemote::preview {

// The standard's "positive motion" column. Left is the face's own left (+x, the viewer's right),
// up is +y, forward is +z (towards the viewer); for rotations it is where positive values turn.
enum class Direction { kNone, kLeft, kRight, kUp, kDown, kForward, kGrowing, kConcaveUpward };

// How the preview applies a FAP.
enum class MotionKind {
  kTranslate,    // moves `point` along `direction` by value x unit
  kEyeYaw,       // turns the eyeball of `point` (3.5 or 3.6) about the vertical axis
  kEyePitch,     // turns it about the horizontal axis
  kPupil,        // grows the pupil of `point`
  kHeadPitch,    // turns the head about 7.1 (top of the spine)
  kHeadYaw,      //
  kHeadRoll,     //
  kUnsupported,  // visemes, expressions and the tongue: listed on stderr, not drawn
};

struct FapMotion {
  int fap;                 // 1..68
  std::string_view point;  // the feature point, "2.1"; "" for FAP 1 and 2
  Direction direction;
  MotionKind kind;
};

// Row for FAP `fap` (1..68).
const FapMotion& fapMotion(int fap);
// All 68 rows, index = fap - 1.
const std::array<FapMotion, kFapCount>& fapMotions();
// The unit vector of a translation direction in face coordinates (x left, y up, z forward);
// zero for kNone, kGrowing and kConcaveUpward.
std::array<double, 3> directionVector(Direction direction);
// "left", "down", ... as the standard writes it.
std::string_view directionName(Direction direction);

}  // namespace facemote::preview
