#include "preview/face_draw.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "preview/smooth_path.h"

namespace facemote::preview {
namespace {

using namespace palette;

// Line widths in model units (mm on the default face), so every cell size looks alike.
constexpr double kOutlineWidth = 0.9;
constexpr double kCreaseWidth = 0.6;
constexpr double kNoseWidth = 0.7;
constexpr double kBrowWidth = 2.6;
constexpr double kUpperLidWidth = 1.0;
constexpr double kLowerLidWidth = 0.45;
constexpr double kLipWidth = 0.5;
constexpr double kMouthLineWidth = 0.8;

void setColour(cairo_t* cr, const Rgb& c) {
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

void stroke(cairo_t* cr, const CellTransform& cell, const Rgb& colour, double width) {
  setColour(cr, colour);
  cairo_set_line_width(cr, width * cell.scale);
  cairo_stroke(cr);
}

std::vector<glm::dvec2> projected(const FacePose& pose, const CellTransform& cell,
                                  const auto& indices) {
  std::vector<glm::dvec2> out;
  for (int i : indices) out.push_back(cell.project(pose.points[i]));
  return out;
}

// Two curves from one corner to the other, as one closed outline.
void addLens(cairo_t* cr, const std::vector<glm::dvec2>& upper, std::vector<glm::dvec2> lower) {
  std::reverse(lower.begin(), lower.end());
  addSmoothCurve(cr, upper, false, true);
  addSmoothCurve(cr, lower, false, false);
  cairo_close_path(cr);
}

void addContour(cairo_t* cr, const FacePose& pose, const CellTransform& cell, const Contour& c) {
  addSmoothCurve(cr, projected(pose, cell, c.points), c.closed, true);
}

// Hair fills the head above the hairline: the hairline, then up past the top of the cell.
void drawHair(cairo_t* cr, const FacePose& pose, const CellTransform& cell, const Contour& hair,
              const Contour& head) {
  cairo_save(cr);
  addContour(cr, pose, cell, head);
  cairo_clip(cr);
  const std::vector<glm::dvec2> line = projected(pose, cell, hair.points);
  addSmoothCurve(cr, line, false, true);
  cairo_line_to(cr, line.back().x, cell.top - cell.size);
  cairo_line_to(cr, line.front().x, cell.top - cell.size);
  cairo_close_path(cr);
  setColour(cr, kHair);
  cairo_fill(cr);
  cairo_restore(cr);
}

struct Stroke {
  Rgb colour;
  double width;
};

// How the contours drawn as lines only are stroked.
Stroke strokeFor(ContourStyle style) {
  switch (style) {
    case ContourStyle::kBrow:
      return {kBrow, kBrowWidth};
    case ContourStyle::kNose:
      return {kLine, kNoseWidth};
    default:
      return {kCrease, kCreaseWidth};
  }
}

void drawContours(cairo_t* cr, const FaceModel& face, const FacePose& pose,
                  const CellTransform& cell) {
  const Contour& head =
      *std::find_if(face.contours.begin(), face.contours.end(),
                    [](const Contour& c) { return c.style == ContourStyle::kHead; });
  for (const Contour& c : face.contours) {
    switch (c.style) {
      case ContourStyle::kEar:
      case ContourStyle::kHead:
        addContour(cr, pose, cell, c);
        setColour(cr, kSkin);
        cairo_fill_preserve(cr);
        stroke(cr, cell, kLine, kOutlineWidth);
        break;
      case ContourStyle::kHair:
        drawHair(cr, pose, cell, c, head);
        addContour(cr, pose, cell, head);  // the outline again, over the hair's edge
        stroke(cr, cell, kLine, kOutlineWidth);
        break;
      case ContourStyle::kCrease:
      case ContourStyle::kNose:
      case ContourStyle::kBrow: {
        const Stroke line = strokeFor(c.style);
        cairo_save(cr);
        addContour(cr, pose, cell, head);  // a puffed cheek's crease ends at the outline
        cairo_clip(cr);
        addContour(cr, pose, cell, c);
        stroke(cr, cell, line.colour, line.width);
        cairo_restore(cr);
        break;
      }
    }
  }
}

// An iris or pupil: a disc facing `gaze`, seen from the front as an ellipse.
void addDisc(cairo_t* cr, const CellTransform& cell, const EyePose& eye, double radius) {
  const glm::dvec2 c = cell.project(eye.irisCentre);
  const double squash = std::max(std::abs(eye.gaze.z), 0.05);
  cairo_save(cr);
  cairo_translate(cr, c.x, c.y);
  cairo_rotate(cr, std::atan2(-eye.gaze.y, eye.gaze.x));  // the squashed axis points along gaze
  cairo_scale(cr, squash * radius * cell.scale, radius * cell.scale);
  cairo_new_sub_path(cr);
  cairo_arc(cr, 0, 0, 1, 0, 2 * std::numbers::pi);
  cairo_restore(cr);
}

void drawEye(cairo_t* cr, const FacePose& pose, const CellTransform& cell, const EyePoints& eye,
             const EyePose& eyePose) {
  const std::vector<int> upperIdx{eye.inner, eye.top, eye.outer};
  const std::vector<int> lowerIdx{eye.inner, eye.bottom, eye.outer};
  const auto upper = projected(pose, cell, upperIdx);
  const auto lower = projected(pose, cell, lowerIdx);
  cairo_save(cr);
  addLens(cr, upper, lower);
  setColour(cr, kEyeWhite);
  cairo_fill_preserve(cr);
  cairo_clip(cr);  // the iris shows only between the lids
  addDisc(cr, cell, eyePose, eyePose.irisRadius);
  setColour(cr, kIris);
  cairo_fill(cr);
  addDisc(cr, cell, eyePose, eyePose.pupilRadius);
  setColour(cr, kPupil);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  addSmoothCurve(cr, lower, false, true);
  stroke(cr, cell, kLine, kLowerLidWidth);
  addSmoothCurve(cr, upper, false, true);
  stroke(cr, cell, kLine, kUpperLidWidth);
}

void drawMouth(cairo_t* cr, const MouthPoints& mouth, const FacePose& pose,
               const CellTransform& cell) {
  addLens(cr, projected(pose, cell, mouth.outerTop), projected(pose, cell, mouth.outerBottom));
  setColour(cr, kLips);
  cairo_fill_preserve(cr);
  stroke(cr, cell, kLine, kLipWidth);
  addLens(cr, projected(pose, cell, mouth.innerTop), projected(pose, cell, mouth.innerBottom));
  setColour(cr, kMouth);
  cairo_fill_preserve(cr);
  stroke(cr, cell, kMouth, kMouthLineWidth);
}

}  // namespace

CellTransform fitCell(const FaceModel& face, double left, double top, double size) {
  double halfWidth = 0, low = HUGE_VAL, high = -HUGE_VAL;
  auto include = [&](int i) {
    halfWidth = std::max(halfWidth, std::abs(face.neutral[i].x));
    low = std::min(low, face.neutral[i].y);
    high = std::max(high, face.neutral[i].y);
  };
  for (const Contour& c : face.contours)
    for (int i : c.points) include(i);
  low -= face.fapu.mns * 1024;  // room for the jaw to open by one MNS0
  const double margin = 0.04 * size;
  CellTransform cell{left, top, size};
  cell.scale = (size - 2 * margin) / std::max(2 * halfWidth, high - low);
  cell.centreX = left + size / 2;
  cell.centreY = top + size / 2 + 0.5 * (high + low) * cell.scale;
  return cell;
}

void drawFace(cairo_t* cr, const FaceModel& face, const FacePose& pose, const CellTransform& cell) {
  cairo_save(cr);
  cairo_rectangle(cr, cell.left, cell.top, cell.size, cell.size);
  cairo_clip(cr);
  setColour(cr, kBackground);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  drawContours(cr, face, pose, cell);
  for (int e = 0; e < 2; ++e) drawEye(cr, pose, cell, face.eyes[e], pose.eyes[e]);
  drawMouth(cr, face.mouth, pose, cell);
  cairo_restore(cr);
}

}  // namespace facemote::preview
