#include "preview/smooth_path.h"

#include <cstddef>

namespace facemote::preview {

void addSmoothCurve(cairo_t* cr, const std::vector<glm::dvec2>& points, bool closed, bool moveTo) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(points.size());
  if (n < 2) return;
  // Neighbours wrap around a loop; an open curve's ends repeat, so its end tangents point along
  // its first and last segments.
  auto at = [&](std::ptrdiff_t i) -> const glm::dvec2& {
    if (closed) return points[static_cast<std::size_t>(((i % n) + n) % n)];
    return points[static_cast<std::size_t>(i < 0 ? 0 : i >= n ? n - 1 : i)];
  };
  if (moveTo) {
    cairo_move_to(cr, points[0].x, points[0].y);
  } else {
    cairo_line_to(cr, points[0].x, points[0].y);
  }
  const std::ptrdiff_t segments = closed ? n : n - 1;
  for (std::ptrdiff_t i = 0; i < segments; ++i) {
    const glm::dvec2 c1 = at(i) + (at(i + 1) - at(i - 1)) / 6.0;
    const glm::dvec2 c2 = at(i + 1) - (at(i + 2) - at(i)) / 6.0;
    const glm::dvec2& end = at(i + 1);
    cairo_curve_to(cr, c1.x, c1.y, c2.x, c2.y, end.x, end.y);
  }
  if (closed) cairo_close_path(cr);
}

}  // namespace facemote::preview
