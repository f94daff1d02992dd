#pragma once
// Drawing a posed face into a square cell with cairo: an orthographic frontal view.
#include <cairo.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "preview/face_model.h"
#include "preview/face_pose.h"

namespace facemote::preview {

struct Rgb {
  double r, g, b;
};

// The drawing's colours (tests look for them in the pixels).
namespace palette {
inline constexpr Rgb kBackground{0.93, 0.94, 0.96};
inline constexpr Rgb kSkin{0.98, 0.87, 0.77};
inline constexpr Rgb kLine{0.36, 0.25, 0.20};
inline constexpr Rgb kCrease{0.78, 0.62, 0.52};
inline constexpr Rgb kHair{0.36, 0.25, 0.17};
inline constexpr Rgb kBrow{0.28, 0.19, 0.13};
inline constexpr Rgb kEyeWhite{1.0, 1.0, 1.0};
inline constexpr Rgb kIris{0.22, 0.45, 0.66};
inline constexpr Rgb kPupil{0.05, 0.05, 0.08};
inline constexpr Rgb kLips{0.80, 0.42, 0.43};
inline constexpr Rgb kMouth{0.33, 0.09, 0.10};
}  // namespace palette

// Where a face lands in a cell: face x (its left) to the right, y up to the top, one scale for
// the whole clip, so a face never resizes as it moves.
struct CellTransform {
  double left = 0, top = 0, size = 0;  // the cell, pixels
  double centreX = 0, centreY = 0;     // pixel of the face's x = 0, y = 0
  double scale = 0;                    // pixels per model unit
  glm::dvec2 project(const glm::dvec3& p) const {
    return {centreX + p.x * scale, centreY - p.y * scale};
  }
};

// Fits the neutral face, with room for the jaw to open by 1024 MNS, into the size x size cell at
// (left, top), centred on x = 0 (so a symmetric face draws symmetrically).
CellTransform fitCell(const FaceModel& face, double left, double top, double size);

// Paints the cell's background and the face, clipped to the cell.
void drawFace(cairo_t* cr, const FaceModel& face, const FacePose& pose, const CellTransform& cell);

}  // namespace facemote::preview
