#pragma once
// Smooth curves through points, for the face's contours: uniform Catmull-Rom splines, which pass
// through every point, as the cubic Beziers cairo draws.
#include <cairo.h>

#include <vector>

#include <glm/vec2.hpp>

namespace facemote::preview {

// Adds the curve through `points` (pixels) to the current path: a closed loop when `closed`.
// Starts a new sub-path when `moveTo`, else continues the current one with a line to the first
// point (so two curves that meet at a corner make one outline). Fewer than two points add nothing.
void addSmoothCurve(cairo_t* cr, const std::vector<glm::dvec2>& points, bool closed, bool moveTo);

}  // namespace facemote::preview
