// The preview's FAP table against a second, independent transcription of ISO/IEC 14496-2
// Annex C (feature point and positive motion of every FAP), and its left/right consistency.
#include "preview/fap_motion.h"

#include <gtest/gtest.h>

#include <sstream>

#include "preview/face_model.h"

namespace facemote::preview {
namespace {

// "FAP point direction", typed from the standard's table separately from fap_motion.cpp.
constexpr const char* kStandard = R"(
3 2.1 down      4 2.2 down      5 2.3 up        6 2.4 left      7 2.5 right
8 2.6 down      9 2.7 down      10 2.8 up       11 2.9 up       12 2.4 up
13 2.5 up       14 2.1 forward  15 2.1 right    16 2.3 forward  17 2.2 forward
18 2.10 up      19 3.1 down     20 3.2 down     21 3.3 up       22 3.4 up
23 3.5 left     24 3.6 left     25 3.5 down     26 3.6 down     27 3.5 forward
28 3.6 forward  29 3.5 growing  30 3.6 growing  31 4.1 up       32 4.2 up
33 4.3 up       34 4.4 up       35 4.5 up       36 4.6 up       37 4.1 right
38 4.2 left     39 5.1 left     40 5.2 right    41 5.3 up       42 5.4 up
43 6.1 right    44 6.1 up       45 6.1 forward  46 6.2 up       48 7.1 down
49 7.1 left     50 7.1 right    51 8.1 down     52 8.2 up       53 8.3 left
54 8.4 right    55 8.5 down     56 8.6 down     57 8.7 up       58 8.8 up
59 8.3 up       60 8.4 up       61 9.1 left     62 9.2 right    63 9.3 up
64 9.3 right    65 10.1 up      66 10.2 up      67 10.3 left    68 10.4 right
)";

TEST(FapMotion, MatchesAnIndependentTranscriptionOfTheStandard) {
  std::istringstream in(kStandard);
  int fap = 0, rows = 0;
  std::string point, direction;
  while (in >> fap >> point >> direction) {
    SCOPED_TRACE("FAP " + std::to_string(fap));
    EXPECT_EQ(fapMotion(fap).point, point);
    EXPECT_EQ(directionName(fapMotion(fap).direction), direction);
    ++rows;
  }
  EXPECT_EQ(rows, 65);  // 3..68 without tongue_roll (47), whose direction is a shape
  EXPECT_EQ(fapMotion(47).direction, Direction::kConcaveUpward);
}

TEST(FapMotion, OnlyVisemesExpressionsAndTheTongueAreUndrawn) {
  for (const FapMotion& m : fapMotions()) {
    const bool undrawn = m.fap <= 2 || (m.fap >= 43 && m.fap <= 47);
    EXPECT_EQ(m.kind == MotionKind::kUnsupported, undrawn) << "FAP " << m.fap;
    // Rotations are exactly the AU FAPs the face draws.
    const bool rotation = m.kind == MotionKind::kEyeYaw || m.kind == MotionKind::kEyePitch ||
                          m.kind == MotionKind::kHeadPitch || m.kind == MotionKind::kHeadYaw ||
                          m.kind == MotionKind::kHeadRoll;
    EXPECT_EQ(rotation, fapInfo(m.fap).unit == FapUnit::kAU && !undrawn) << "FAP " << m.fap;
  }
}

// A left FAP acts on a point on the face's left (x > 0 in the default face), its partner on the
// mirror point, with the mirrored direction (eyeball yaw excepted: both eyes turn "left").
TEST(FapMotion, LeftAndRightPartnersMirror) {
  const FaceModel& face = defaultFaceModel();
  for (const FapMotion& m : fapMotions()) {
    const FapInfo& info = fapInfo(m.fap);
    if (m.kind == MotionKind::kUnsupported || info.side != Side::kLeft) continue;
    SCOPED_TRACE("FAP " + std::to_string(m.fap));
    const FapMotion& partner = fapMotion(info.mirror);
    const auto& p = face.neutral[face.point(m.point)];
    const auto& q = face.neutral[face.point(partner.point)];
    EXPECT_GT(p.x, 0);
    EXPECT_EQ(p.x, -q.x);
    EXPECT_EQ(p.y, q.y);
    EXPECT_EQ(p.z, q.z);
    const auto d = directionVector(m.direction), e = directionVector(partner.direction);
    if (m.kind == MotionKind::kEyeYaw) {
      EXPECT_EQ(m.direction, partner.direction);
    } else {
      EXPECT_EQ(d[0], -e[0]);
      EXPECT_EQ(d[1], e[1]);
      EXPECT_EQ(d[2], e[2]);
    }
  }
}

}  // namespace
}  // namespace facemote::preview
