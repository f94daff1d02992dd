#pragma once
// Drawing a posed face into a square cell with cairo: an orthographic frontal view.
#include <cairo.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "face_model.h"
#include "face_pose.h"

namespace facemote::preview {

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
