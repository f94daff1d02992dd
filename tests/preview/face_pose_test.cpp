// Geometry: every FAP the preview draws moves its feature point as the FAP table says, by
// value x FAPU, and nothing else; the jaw, the eyelids, the eyes and the head, in the drawing's
// own pixels.
#include "preview/face_pose.h"

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "preview/face_draw.h"
#include "preview/fap_motion.h"
#include "tests/preview/preview_test_support.h"

namespace facemote::preview {
namespace {

using support::face;
using support::only;

// Points the jaw carries (2.1 itself with weight 1), or weight 0.
double jawWeight(int point) {
  if (point == face().point("2.1")) return 1.0;
  for (const auto& [p, w] : face().jaw)
    if (p == point) return w;
  return 0.0;
}

bool movesJaw(int fap) {
  return fapMotion(fap).point == "2.1";
}

TEST(FacePose, NeutralIsTheNeutralFace) {
  const FacePose pose = poseFace(face(), FapValues{});
  ASSERT_EQ(pose.points.size(), face().neutral.size());
  for (size_t i = 0; i < pose.points.size(); ++i) {
    EXPECT_EQ(pose.points[i], face().neutral[i]) << face().pointNames[i];
  }
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(pose.eyes[e].gaze, glm::dvec3(0, 0, 1));
    EXPECT_NEAR(glm::distance(pose.eyes[e].irisCentre, face().neutral[face().eyes[e].pupil]), 0,
                1e-12);
  }
}

// For each translating FAP, at +300 and (bidirectional) -300: its point moves by exactly
// value x FAPU along the standard's direction; other points stay, except what the jaw carries.
TEST(FacePose, EveryTranslatingFapMovesItsPointAsTheTableSays) {
  for (const FapMotion& m : fapMotions()) {
    if (m.kind != MotionKind::kTranslate) continue;
    for (double value : {300.0, -300.0}) {
      SCOPED_TRACE("FAP " + std::to_string(m.fap) + " = " + std::to_string(value));
      const std::vector<glm::dvec3> p = deformPoints(face(), only(m.fap, value));
      const auto d = directionVector(m.direction);
      const double used = fapInfo(m.fap).bidirectional ? value : std::max(0.0, value);
      const glm::dvec3 move =
          used * face().fapu.perUnit(fapInfo(m.fap).unit) * glm::dvec3(d[0], d[1], d[2]);
      const int target = face().point(m.point);
      for (size_t i = 0; i < p.size(); ++i) {
        const double weight = movesJaw(m.fap) ? jawWeight(static_cast<int>(i))
                                              : (static_cast<int>(i) == target ? 1.0 : 0.0);
        const glm::dvec3 expected = face().neutral[i] + weight * move;
        EXPECT_NEAR(glm::distance(p[i], expected), 0, 1e-12) << face().pointNames[i];
      }
    }
  }
}

// The same in the drawing: x and y motions move the drawn point by value x FAPU x scale, left to
// the image's right and up to its top.
TEST(FacePose, DirectionsHoldInTheDrawing) {
  const CellTransform cell = fitCell(face(), 0, 0, 256);
  for (const FapMotion& m : fapMotions()) {
    if (m.kind != MotionKind::kTranslate || m.direction == Direction::kForward) continue;
    SCOPED_TRACE("FAP " + std::to_string(m.fap));
    const int i = face().point(m.point);
    const glm::dvec2 before = cell.project(poseFace(face(), FapValues{}).points[i]);
    // The inner lips touch at neutral: they move apart here, so the contact rule stays out.
    const bool innerLip = m.fap == 4 || m.fap == 5 || (m.fap >= 8 && m.fap <= 11);
    const double value = innerLip ? -200.0 : 200.0;
    const glm::dvec2 after = cell.project(poseFace(face(), only(m.fap, value)).points[i]);
    const double pixels = value * face().fapu.perUnit(fapInfo(m.fap).unit) * cell.scale;
    const glm::dvec2 expected = m.direction == Direction::kLeft    ? glm::dvec2(pixels, 0)
                                : m.direction == Direction::kRight ? glm::dvec2(-pixels, 0)
                                : m.direction == Direction::kUp    ? glm::dvec2(0, -pixels)
                                                                   : glm::dvec2(0, pixels);
    EXPECT_NEAR(after.x - before.x, expected.x, 1e-9);
    EXPECT_NEAR(after.y - before.y, expected.y, 1e-9);
  }
}

TEST(FacePose, UnidirectionalFapsIgnoreNegativeValues) {
  for (int fap : {3, 14, 41, 42}) {
    EXPECT_EQ(deformPoints(face(), only(fap, -500)), face().neutral) << "FAP " << fap;
  }
}

TEST(FacePose, OpenJaw1024MovesChinAndLowerLipDownByOneMns) {
  const CellTransform cell = fitCell(face(), 0, 0, 256);
  const FacePose neutral = poseFace(face(), FapValues{});
  const FacePose open = poseFace(face(), only(3, 1024));
  const double mnsPixels =
      (face().neutral[face().point("9.15")].y - face().neutral[face().point("2.2")].y) * cell.scale;
  ASSERT_GT(mnsPixels, 10);
  for (const char* name : {"2.1", "2.3", "2.8", "2.9", "8.2", "8.7", "8.8"}) {
    const int i = face().point(name);
    const glm::dvec2 d = cell.project(open.points[i]) - cell.project(neutral.points[i]);
    EXPECT_NEAR(d.y, mnsPixels, 1e-9) << name;
    EXPECT_NEAR(d.x, 0, 1e-12) << name;
  }
  for (const char* name : {"2.2", "8.1", "9.15", "3.5"}) {  // the upper face stays
    const int i = face().point(name);
    EXPECT_EQ(open.points[i], neutral.points[i]) << name;
  }
}

TEST(FacePose, EyelidsClose) {
  const EyePoints& left = face().eyes[0];
  const EyePoints& right = face().eyes[1];
  FapValues v = only(19, 1024);  // close_t_l_eyelid: IRISD0, the whole opening
  FacePose pose = poseFace(face(), v);
  EXPECT_NEAR(pose.points[left.top].y, pose.points[left.bottom].y, 1e-12);
  EXPECT_NEAR(pose.points[left.bottom].y, face().neutral[left.bottom].y, 1e-12);
  EXPECT_EQ(pose.points[right.top], face().neutral[right.top]);
  v[21 - 1] = 512;  // with the lower lid too, they meet above it
  pose = poseFace(face(), v);
  EXPECT_NEAR(pose.points[left.top].y, pose.points[left.bottom].y, 1e-12);
  EXPECT_GT(pose.points[left.bottom].y, face().neutral[left.bottom].y);
  v = only(19, 1400);  // past closed: the lids meet halfway and never cross
  pose = poseFace(face(), v);
  EXPECT_NEAR(pose.points[left.top].y, pose.points[left.bottom].y, 1e-12);
}

TEST(FacePose, InnerLipsMeetRatherThanCross) {
  const MouthPoints& m = face().mouth;
  const FacePose pose = poseFace(face(), only(5, 600));  // raise_b_midlip past the upper lip
  EXPECT_NEAR(pose.points[m.innerBottom[2]].y, pose.points[m.innerTop[2]].y, 1e-12);
  EXPECT_GT(pose.points[m.innerTop[2]].y, face().neutral[m.innerTop[2]].y);  // pushed up halfway
}

TEST(FacePose, HeadYawMovesTheNoseTipSideways) {
  const CellTransform cell = fitCell(face(), 0, 0, 256);
  const int nose = face().point("9.3");
  const glm::dvec3 r = face().neutral[nose] - face().neutral[face().pivot];
  const double angle = 20000e-5;  // 20000 AU, to the head's left
  const glm::dvec2 before = cell.project(face().neutral[nose]);
  const glm::dvec2 after = cell.project(poseFace(face(), only(49, 20000)).points[nose]);
  const double expected = (r.x * std::cos(angle) + r.z * std::sin(angle) - r.x) * cell.scale;
  EXPECT_GT(after.x - before.x, 5);  // to the image's right: the face's left
  EXPECT_NEAR(after.x - before.x, expected, 1e-9);
  EXPECT_NEAR(after.y, before.y, 1e-9);
  const glm::dvec2 back = cell.project(poseFace(face(), only(49, -20000)).points[nose]);
  EXPECT_NEAR(back.x - before.x, -(after.x - before.x), 1e-9);
}

TEST(FacePose, HeadPitchAndRollTurnAsTheTableSays) {
  const CellTransform cell = fitCell(face(), 0, 0, 256);
  const int nose = face().point("9.3"), top = face().point("11.4");
  const auto moved = [&](int fap, int point) {
    return cell.project(poseFace(face(), only(fap, 10000)).points[point]) -
           cell.project(face().neutral[point]);
  };
  EXPECT_GT(moved(48, nose).y, 1);  // pitch down: the nose tip goes down the image
  EXPECT_LT(moved(50, top).x, -1);  // roll right: the top of the head to the face's right
}

TEST(FacePose, EyeballsTurnAndPupilsGrow) {
  for (int e = 0; e < 2; ++e) {
    SCOPED_TRACE(e == 0 ? "left eye" : "right eye");
    const int yaw = 23 + e, pitch = 25 + e, dilate = 29 + e;
    const EyePose neutral = poseFace(face(), FapValues{}).eyes[e];
    const EyePose left = poseFace(face(), only(yaw, 20000)).eyes[e];
    EXPECT_GT(left.irisCentre.x, neutral.irisCentre.x + 1);  // yaw: to the face's left
    EXPECT_LT(left.gaze.z, 1);
    const EyePose down = poseFace(face(), only(pitch, 20000)).eyes[e];
    EXPECT_LT(down.irisCentre.y, neutral.irisCentre.y - 1);  // pitch: down
    EXPECT_GT(poseFace(face(), only(dilate, 200)).eyes[e].pupilRadius, neutral.pupilRadius);
    // The other eye does not move.
    EXPECT_EQ(poseFace(face(), only(yaw, 20000)).eyes[1 - e].irisCentre,
              poseFace(face(), FapValues{}).eyes[1 - e].irisCentre);
  }
}

}  // namespace
}  // namespace facemote::preview
