#pragma once
// A face at one frame: the FAP values applied to a face model's neutral points, as the MPEG-4
// FAP table defines each one, then the eyes and the head turned.
#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "core_cpu/clip.h"
#include "preview/face_model.h"

namespace facemote::preview {

// One frame's FAP values, index = FAP number - 1 (FAPs 1 and 2 are 0).
using FapValues = std::array<double, kFapCount>;

// The values a player shows at `frame`: the clip's, which hold masked-out values
// (docs/algorithm.md, the hold rule).
FapValues fapValuesAt(const Clip& clip, int frame);

struct EyePose {
  glm::dvec3 irisCentre;  // on the eyeball's surface, after the head's rotation
  glm::dvec3 gaze;        // unit vector the iris faces
  double irisRadius = 0;  // IRISD0 / 2
  double pupilRadius = 0;
};

struct FacePose {
  std::vector<glm::dvec3> points;  // as FaceModel::neutral, posed and turned
  std::array<EyePose, 2> eyes;     // [0] left, [1] right
};

// The neutral points moved by the translating FAPs and the jaw, before any rotation: each FAP
// moves its feature point by value x FAPU along its direction (a unidirectional FAP's negative
// values count as 0); FAPs 3, 14 and 15 move the jaw (2.1), which carries the model's jaw points
// with their weights.
std::vector<glm::dvec3> deformPoints(const FaceModel& face, const FapValues& values);

// deformPoints, then eyelids and inner lips that would pass through each other meet halfway
// between, then the eyeballs turn (FAPs 23-26) about their centres and the head (48-50) about 7.1.
FacePose poseFace(const FaceModel& face, const FapValues& values);

// The head's rotation (FAPs 48-50) applied to a direction in face coordinates.
glm::dvec3 turnHead(const FapValues& values, const glm::dvec3& v);

}  // namespace facemote::preview
