#pragma once
// The face `facemote preview` draws: neutral 3-D MPEG-4 feature points, the FAPUs derived from
// them as the standard defines, and the contours drawn through them. Read from JSON (the default
// is data/face/default_face.json, embedded); docs/preview.md has the schema.
#include <array>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

#include "core_cpu/fap_table.h"

namespace facemote::preview {

// Model units (the default face uses mm) per FAP unit: FAPU0 / 1024 (ISO/IEC 14496-2, Table C-1).
struct Fapu {
  double es = 0;     // eye separation 3.5.x - 3.6.x
  double ens = 0;    // eye-nose separation 3.5.y - 9.15.y
  double mns = 0;    // mouth-nose separation 9.15.y - 2.2.y
  double mw = 0;     // mouth width 8.3.x - 8.4.x
  double irisd = 0;  // iris diameter = eyelid separation 3.1.y - 3.3.y
  // Model units per unit of `unit`; radians for AU (1e-5 rad); 0 for kNone.
  double perUnit(FapUnit unit) const;
};

// How a contour is drawn; also the drawing order (ears first, brows last).
enum class ContourStyle { kEar, kHead, kHair, kCrease, kNose, kBrow };

struct Contour {
  std::string name;
  ContourStyle style;
  bool closed = false;
  std::vector<int> points;  // indices into FaceModel::neutral
};

// The five points of one eye, as indices.
struct EyePoints {
  int outer, inner, top, bottom, pupil;
};

// Lip contours from one corner to the other, right (2.5 / 8.4) first, as indices; upper and
// lower contours pair up index by index.
struct MouthPoints {
  std::array<int, 5> innerTop, innerBottom, outerTop, outerBottom;
};

struct FaceModel {
  std::string source;  // the file, or "default face"
  std::string name;
  std::vector<std::string> pointNames;  // "2.1", ...
  std::vector<glm::dvec3> neutral;      // x to the face's left, y up, z forward
  Fapu fapu;
  double eyeballRadius = 0;
  double pupilRadius = 0;
  std::vector<std::pair<int, double>> jaw;  // points the jaw carries, with their weight in [0, 1]
  std::vector<Contour> contours;
  std::array<int, kFapCount> fapPoint{};  // the point each FAP moves (index); -1 if none
  std::array<EyePoints, 2> eyes{};        // [0] left, [1] right
  MouthPoints mouth{};
  int pivot = -1;  // 7.1, the top of the spine: the head turns about it

  // Index of the point called `name`; throws std::out_of_range if the model lacks it.
  int point(std::string_view name) const;

 private:
  friend FaceModel parseFaceModel(const nlohmann::json&, const std::string&);
  std::unordered_map<std::string, int> index_;
};

// Validates `document` as a face model; errors are InputError "SOURCE: JSON.PATH: what".
FaceModel parseFaceModel(const nlohmann::json& document, const std::string& source);
// Reads and validates a face model file (at most 1 MiB). Throws InputError.
FaceModel loadFaceModel(const std::string& path);
// The embedded default face (data/face/default_face.json).
const FaceModel& defaultFaceModel();

}  // namespace facemote::preview
