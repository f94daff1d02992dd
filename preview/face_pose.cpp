#include "preview/face_pose.h"

#include <algorithm>
#include <cmath>

#include "preview/fap_motion.h"

namespace facemote::preview {
namespace {

constexpr double kAu = 1e-5;  // radians per AU
const std::string_view kJaw = "2.1";

// A FAP's value as the face uses it: unidirectional FAPs move only one way.
double effectiveValue(const FapValues& values, int fap) {
  const double v = values[fap - 1];
  return fapInfo(fap).bidirectional ? v : std::max(0.0, v);
}

glm::dvec3 translation(const FaceModel& face, const FapValues& values, int fap) {
  const auto d = directionVector(fapMotion(fap).direction);
  const double amount = effectiveValue(values, fap) * face.fapu.perUnit(fapInfo(fap).unit);
  return amount * glm::dvec3(d[0], d[1], d[2]);
}

// Two points that would pass through each other vertically (`upper` below `lower`) meet halfway.
void meetHalfway(glm::dvec3& upper, glm::dvec3& lower) {
  if (upper.y >= lower.y) return;
  const double mid = 0.5 * (upper.y + lower.y);
  upper.y = mid;
  lower.y = mid;
}

void applyContacts(const FaceModel& face, std::vector<glm::dvec3>& p) {
  for (const EyePoints& eye : face.eyes) meetHalfway(p[eye.top], p[eye.bottom]);
  for (int i = 1; i < 4; ++i) meetHalfway(p[face.mouth.innerTop[i]], p[face.mouth.innerBottom[i]]);
}

// The value of the FAP of `kind` that acts on point `point`, or 0.
double valueFor(const FaceModel& face, const FapValues& values, MotionKind kind, int point) {
  for (const FapMotion& m : fapMotions()) {
    if (m.kind == kind && face.fapPoint[m.fap - 1] == point) return effectiveValue(values, m.fap);
  }
  return 0.0;
}

EyePose poseEye(const FaceModel& face, const FapValues& values, const EyePoints& eye,
                const glm::dvec3& pupil) {
  const double yaw = valueFor(face, values, MotionKind::kEyeYaw, eye.pupil) * kAu;      // + left
  const double pitch = valueFor(face, values, MotionKind::kEyePitch, eye.pupil) * kAu;  // + down
  const glm::dvec3 centre = pupil - glm::dvec3(0, 0, face.eyeballRadius);
  EyePose pose;
  pose.gaze = {std::sin(yaw) * std::cos(pitch), -std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
  pose.irisCentre = centre + face.eyeballRadius * pose.gaze;
  pose.irisRadius = face.fapu.irisd * 1024 / 2;
  // The pupil's diameter grows by the value in IRISD; it stays inside the iris.
  const double dilate = valueFor(face, values, MotionKind::kPupil, eye.pupil) * face.fapu.irisd;
  pose.pupilRadius =
      std::clamp(face.pupilRadius + dilate / 2, 0.05 * pose.irisRadius, 0.95 * pose.irisRadius);
  return pose;
}

}  // namespace

FapValues fapValuesAt(const Clip& clip, int frame) {
  FapValues v{};
  for (int fap = 3; fap <= kFapCount; ++fap) v[fap - 1] = clip.value(frame, fap);
  return v;
}

std::vector<glm::dvec3> deformPoints(const FaceModel& face, const FapValues& values) {
  std::vector<glm::dvec3> p = face.neutral;
  const int jaw = face.point(kJaw);
  glm::dvec3 jawMove(0.0);
  for (const FapMotion& m : fapMotions()) {
    if (m.kind != MotionKind::kTranslate) continue;
    const glm::dvec3 d = translation(face, values, m.fap);
    if (face.fapPoint[m.fap - 1] == jaw) {
      jawMove += d;
    } else {
      p[face.fapPoint[m.fap - 1]] += d;
    }
  }
  p[jaw] += jawMove;
  for (const auto& [point, weight] : face.jaw) p[point] += weight * jawMove;
  return p;
}

glm::dvec3 turnHead(const FapValues& values, const glm::dvec3& v) {
  const double pitch = values[48 - 1] * kAu;  // + down: forward turns to -y
  const double yaw = values[49 - 1] * kAu;    // + left: forward turns to +x
  const double roll = values[50 - 1] * kAu;   // + right: up turns to -x
  glm::dvec3 r = v;
  r = {r.x * std::cos(roll) - r.y * std::sin(roll), r.x * std::sin(roll) + r.y * std::cos(roll),
       r.z};
  r = {r.x, r.y * std::cos(pitch) - r.z * std::sin(pitch),
       r.y * std::sin(pitch) + r.z * std::cos(pitch)};
  r = {r.x * std::cos(yaw) + r.z * std::sin(yaw), r.y, -r.x * std::sin(yaw) + r.z * std::cos(yaw)};
  return r;
}

FacePose poseFace(const FaceModel& face, const FapValues& values) {
  FacePose pose;
  pose.points = deformPoints(face, values);
  applyContacts(face, pose.points);
  for (int e = 0; e < 2; ++e) {
    pose.eyes[e] = poseEye(face, values, face.eyes[e], pose.points[face.eyes[e].pupil]);
  }
  const glm::dvec3 pivot = face.neutral[face.pivot];
  for (glm::dvec3& p : pose.points) p = pivot + turnHead(values, p - pivot);
  for (EyePose& eye : pose.eyes) {
    eye.irisCentre = pivot + turnHead(values, eye.irisCentre - pivot);
    eye.gaze = turnHead(values, eye.gaze);
  }
  return pose;
}

}  // namespace facemote::preview
