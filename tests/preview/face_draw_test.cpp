// Pixels agree with the geometry: the neutral face is drawn where its points are, the jaw opens
// by one MNS, a closed eye shows no eye, and a symmetric clip draws a mirror-symmetric face.
#include "preview/face_draw.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core_cpu/fap_io.h"
#include "tests/preview/preview_test_support.h"
#include "tests/test_data.h"

namespace facemote::preview {
namespace {

using support::face;
using support::Image;
using support::only;

constexpr int kSize = 256;
const uint32_t kWhite = support::pixelOf(palette::kEyeWhite);
const uint32_t kPupil = support::pixelOf(palette::kPupil);
const uint32_t kIris = support::pixelOf(palette::kIris);
const uint32_t kSkin = support::pixelOf(palette::kSkin);
const uint32_t kHair = support::pixelOf(palette::kHair);
const uint32_t kBackground = support::pixelOf(palette::kBackground);

uint32_t pixelAt(const Image& image, const glm::dvec2& p) {
  return image.at(static_cast<int>(p.x), static_cast<int>(p.y));
}

TEST(FaceDraw, NeutralFaceIsDrawnWhereItsPointsAre) {
  CellTransform cell;
  const Image image = support::drawCell(face(), FapValues{}, kSize, &cell);
  for (const EyePoints& eye : face().eyes) {
    const glm::dvec2 pupil = cell.project(face().neutral[eye.pupil]);
    const glm::dvec2 inner = cell.project(face().neutral[eye.inner]);
    EXPECT_LE(support::channelDistance(pixelAt(image, pupil), kPupil), 8);
    // Between the iris and the inner corner: the white of the eye.
    const glm::dvec2 white = pupil + 0.68 * (inner - pupil);
    EXPECT_LE(support::channelDistance(pixelAt(image, white), kWhite), 8);
    const glm::dvec2 iris = pupil + 0.3 * (inner - pupil);
    EXPECT_LE(support::channelDistance(pixelAt(image, iris), kIris), 8);
  }
  const glm::dvec2 forehead = cell.project({0, 40, 0}), hair = cell.project({0, 85, 0});
  EXPECT_LE(support::channelDistance(pixelAt(image, forehead), kSkin), 8);
  EXPECT_LE(support::channelDistance(pixelAt(image, hair), kHair), 8);
  EXPECT_LE(support::channelDistance(image.at(2, 2), kBackground), 2);
}

// The lowest drawn row of the chin's outline, in the centre column.
int chinBottom(const Image& image) {
  const int x = image.width / 2;
  for (int y = image.height - 1; y >= 0; --y) {
    if (support::channelDistance(image.at(x, y), kBackground) > 40) return y;
  }
  return -1;
}

TEST(FaceDraw, OpenJawDrawsTheChinOneMnsLower) {
  CellTransform cell;
  const Image neutral = support::drawCell(face(), FapValues{}, kSize, &cell);
  const Image open = support::drawCell(face(), only(3, 1024), kSize);
  const double mnsPixels = face().fapu.mns * 1024 * cell.scale;
  EXPECT_NEAR(chinBottom(open) - chinBottom(neutral), mnsPixels, 1.0);  // a pixel row's rounding
  EXPECT_GT(mnsPixels, 10);
}

// Pixels of the eye white or iris within an eye's corners and lids.
int eyePixels(const Image& image, const CellTransform& cell, const EyePoints& eye) {
  const glm::dvec2 a = cell.project(face().neutral[eye.inner]);
  const glm::dvec2 b = cell.project(face().neutral[eye.outer]);
  const glm::dvec2 top = cell.project(face().neutral[eye.top]);
  const glm::dvec2 bottom = cell.project(face().neutral[eye.bottom]);
  const int x0 = static_cast<int>(std::min(a.x, b.x)), x1 = static_cast<int>(std::max(a.x, b.x));
  const int y0 = static_cast<int>(top.y) - 2, y1 = static_cast<int>(bottom.y) + 3;
  return support::countNear(image, kWhite, x0, y0, x1, y1, 24) +
         support::countNear(image, kIris, x0, y0, x1, y1, 24);
}

TEST(FaceDraw, ClosedLeftLidHidesTheLeftEyeOnly) {
  CellTransform cell;
  const Image open = support::drawCell(face(), FapValues{}, kSize, &cell);
  FapValues v = only(19, 1024);  // close_t_l_eyelid
  const Image closed = support::drawCell(face(), v, kSize);
  v[21 - 1] = 300;  // with the lower lid rising to meet it
  const Image both = support::drawCell(face(), v, kSize);
  const EyePoints& left = face().eyes[0];
  const EyePoints& right = face().eyes[1];
  EXPECT_GT(eyePixels(open, cell, left), 30);
  EXPECT_EQ(eyePixels(closed, cell, left), 0);
  EXPECT_EQ(eyePixels(both, cell, left), 0);
  EXPECT_EQ(eyePixels(closed, cell, right), eyePixels(open, cell, right));
  // The face's left is the image's right.
  EXPECT_GT(cell.project(face().neutral[left.pupil]).x, kSize / 2.0);
}

// Copies each left FAP's value to its right partner (eyeball yaw negated: a mirrored gaze turns
// the other way) and zeroes the sideways centre FAPs.
FapValues symmetric(const FapValues& values) {
  FapValues v = values;
  for (const FapInfo& info : fapTable()) {
    if (info.side == Side::kLeft) {
      const bool yaw = info.number == 23;
      v[info.mirror - 1] = yaw ? -v[info.number - 1] : v[info.number - 1];
    }
  }
  for (int fap : {15, 49, 50, 64}) v[fap - 1] = 0;  // shift_jaw, head yaw/roll, bend_nose
  return v;
}

struct MirrorError {
  double mean = 0;  // mean channel difference, of 255
  int over = 0;     // pixels more than 64 apart in some channel
};

MirrorError mirrorError(const Image& image) {
  MirrorError e;
  double sum = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const int d = support::channelDistance(image.at(x, y), image.at(image.width - 1 - x, y));
      sum += d;
      e.over += d > 64;
    }
  }
  e.mean = sum / (image.width * image.height);
  return e;
}

// Antialiasing is the only asymmetry: cairo samples each pixel's coverage independently of the
// direction a curve is traced, so a mirrored path covers the mirrored pixels up to rounding. The
// bounds (mean 0.1 of 255, no pixel off by more than 64) fail for a real asymmetry, as the head
// turned by 1 degree shows.
TEST(FaceDraw, SymmetricClipDrawsMirrorSymmetricFaces) {
  const Clip clip = readFap(facemote::test::sharedDataDir() + "/xface/beg.fap");
  for (int frame : {0, 20, 45, 60, 90}) {
    SCOPED_TRACE("beg.fap frame " + std::to_string(frame));
    const FapValues v = symmetric(fapValuesAt(clip, frame));
    const MirrorError e = mirrorError(support::drawCell(face(), v, kSize));
    EXPECT_LT(e.mean, 0.1);
    EXPECT_EQ(e.over, 0);
    FapValues turned = v;
    turned[49 - 1] = 1745;  // 1 degree of head yaw
    const MirrorError t = mirrorError(support::drawCell(face(), turned, kSize));
    EXPECT_TRUE(t.mean >= 0.1 || t.over > 0) << "mean " << t.mean << ", over " << t.over;
  }
}

}  // namespace
}  // namespace facemote::preview
