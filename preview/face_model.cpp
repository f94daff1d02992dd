#include "preview/face_model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "core_cpu/error.h"
#include "core_cpu/json_file.h"
#include "data/face/default_face_json.h"
#include "preview/fap_motion.h"

namespace facemote::preview {
namespace {

using nlohmann::json;

// Bounds that keep a face file's work small whatever it says.
constexpr std::size_t kMaxPoints = 256;
constexpr std::size_t kMaxContours = 64;
constexpr std::size_t kMaxContourPoints = 64;
constexpr double kMaxCoordinate = 1e4;

constexpr std::array<std::pair<std::string_view, ContourStyle>, 6> kStyles{{
    {"ear", ContourStyle::kEar},
    {"head", ContourStyle::kHead},
    {"hair", ContourStyle::kHair},
    {"crease", ContourStyle::kCrease},
    {"nose", ContourStyle::kNose},
    {"brow", ContourStyle::kBrow},
}};

// Eyes and lips are drawn by fixed rules from these standard points (docs/preview.md).
constexpr std::array<std::array<std::string_view, 5>, 2> kEyeNames{{
    {"3.7", "3.11", "3.1", "3.3", "3.5"},  // left: outer, inner, top, bottom, pupil
    {"3.12", "3.8", "3.2", "3.4", "3.6"},  // right
}};
constexpr std::array<std::string_view, 5> kInnerTop{"2.5", "2.7", "2.2", "2.6", "2.4"};
constexpr std::array<std::string_view, 5> kInnerBottom{"2.5", "2.9", "2.3", "2.8", "2.4"};
constexpr std::array<std::string_view, 5> kOuterTop{"8.4", "8.6", "8.1", "8.5", "8.3"};
constexpr std::array<std::string_view, 5> kOuterBottom{"8.4", "8.8", "8.2", "8.7", "8.3"};

// "G.N" with one or two digits each: the standard's feature point names.
bool isFeaturePointName(const std::string& name) {
  const std::size_t dot = name.find('.');
  auto digits = [](std::string_view s) {
    return !s.empty() && s.size() <= 2 &&
           std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
  };
  return dot != std::string::npos && digits(std::string_view(name).substr(0, dot)) &&
         digits(std::string_view(name).substr(dot + 1));
}

// A feature point ("G.N", one or two digits each, as the standard names them) or a shape point
// of the model's own (lower-case letters, digits and '_', starting with a letter).
bool isPointName(const std::string& name) {
  const bool shape =
      !name.empty() && name.size() <= 32 && std::islower(static_cast<unsigned char>(name[0])) &&
      std::all_of(name.begin(), name.end(),
                  [](unsigned char c) { return std::islower(c) || std::isdigit(c) || c == '_'; });
  return shape || isFeaturePointName(name);
}

glm::dvec3 readPoint(const json& value, const JsonPath& at) {
  if (!value.is_array() || value.size() != 3) {
    at.fail("expected [x, y, z], found " + std::string(value.type_name()));
  }
  glm::dvec3 p;
  for (int i = 0; i < 3; ++i) {
    p[i] = (at / std::to_string(i)).number(value[i]);
    if (std::abs(p[i]) > kMaxCoordinate) (at / std::to_string(i)).fail("expected |v| <= 10000");
  }
  return p;
}

struct Required {
  std::string_view name;
  std::string why;
};

// Every point the preview needs, with the reason it needs it.
std::vector<Required> requiredPoints() {
  std::vector<Required> out;
  for (const FapMotion& m : fapMotions()) {
    if (m.kind == MotionKind::kUnsupported) continue;
    out.push_back({m.point, "FAP " + std::to_string(m.fap) + " " +
                                std::string(fapInfo(m.fap).name) + " moves it"});
  }
  for (const auto& eye : kEyeNames)
    for (std::string_view name : eye) out.push_back({name, "the eyes are drawn from it"});
  for (const auto* lip : {&kInnerTop, &kInnerBottom, &kOuterTop, &kOuterBottom})
    for (std::string_view name : *lip) out.push_back({name, "the lips are drawn from it"});
  out.push_back({"9.15", "ENS and MNS are measured from it"});
  return out;
}

void readPoints(const json& document, const JsonPath& root, FaceModel& face,
                std::unordered_map<std::string, int>& index) {
  const JsonPath at = root / "points";
  const json& points = root.member(document, "points");
  at.requireObject(points);
  if (points.size() > kMaxPoints) at.fail("expected at most 256 points");
  for (const auto& [name, value] : points.items()) {
    if (!isPointName(name)) {
      (at / name).fail(
          "expected a feature point name like \"2.1\" or a shape point name like "
          "\"skull_l\"");
    }
    index[name] = static_cast<int>(face.neutral.size());
    face.pointNames.push_back(name);
    face.neutral.push_back(readPoint(value, at / name));
  }
  for (const Required& r : requiredPoints()) {
    if (!index.count(std::string(r.name))) {
      at.fail("missing feature point " + std::string(r.name) + " (" + r.why + ")");
    }
  }
}

// FAPU0 = the distances of Table C-1 on the neutral face; each must be positive.
Fapu deriveFapu(const FaceModel& face, const JsonPath& at) {
  auto p = [&](const char* name) { return face.neutral[face.point(name)]; };
  struct Unit {
    const char* what;
    double value;
  };
  const std::array<Unit, 5> units{{
      {"ES0 = 3.5.x - 3.6.x (eye separation)", p("3.5").x - p("3.6").x},
      {"ENS0 = 3.5.y - 9.15.y (eye-nose separation)", p("3.5").y - p("9.15").y},
      {"MNS0 = 9.15.y - 2.2.y (mouth-nose separation)", p("9.15").y - p("2.2").y},
      {"MW0 = 8.3.x - 8.4.x (mouth width)", p("8.3").x - p("8.4").x},
      {"IRISD0 = 3.1.y - 3.3.y (iris diameter, the eyelids' separation)", p("3.1").y - p("3.3").y},
  }};
  for (const Unit& u : units) {
    if (!(u.value > 0))
      at.fail(std::string("expected ") + u.what + " > 0, found " + std::to_string(u.value));
  }
  return {units[0].value / 1024, units[1].value / 1024, units[2].value / 1024,
          units[3].value / 1024, units[4].value / 1024};
}

double boundedNumber(const json& document, const JsonPath& root, const char* key, double hi,
                     const std::string& bound) {
  const double v = (root / key).number(root.member(document, key));
  if (!(v > 0 && v < hi)) (root / key).fail("expected a number > 0 and < " + bound);
  return v;
}

int knownPoint(const json& value, const JsonPath& at, const FaceModel& face) {
  if (!value.is_string()) at.fail("expected a feature point name, found " + value.dump());
  try {
    return face.point(value.get<std::string>());
  } catch (const std::out_of_range&) {
    at.fail("unknown feature point " + value.dump() + " (not in points)");
  }
}

void readJaw(const json& document, const JsonPath& root, FaceModel& face) {
  const JsonPath at = root / "jaw";
  const json& jaw = root.member(document, "jaw");
  at.requireObject(jaw);
  for (const auto& [name, weight] : jaw.items()) {
    if (name == "2.1")
      (at / name).fail("is the jaw itself (FAPs 3, 14 and 15 move it); leave it out");
    const int i = knownPoint(json(name), at / name, face);
    const double w = (at / name).number(weight);
    if (!(w >= 0 && w <= 1)) (at / name).fail("expected a weight in [0, 1]");
    face.jaw.emplace_back(i, w);
  }
}

Contour readContour(const json& value, const JsonPath& at, const FaceModel& face) {
  at.onlyKeys(value, {"name", "style", "closed", "points"});
  Contour c;
  const json& name = at.member(value, "name");
  if (!name.is_string()) (at / "name").fail("expected a string");
  c.name = name.get<std::string>();
  const json& style = at.member(value, "style");
  const auto it = std::find_if(kStyles.begin(), kStyles.end(), [&](const auto& s) {
    return style.is_string() && style.get<std::string>() == s.first;
  });
  if (it == kStyles.end()) {
    (at / "style")
        .fail("expected one of ear, head, hair, crease, nose, brow; found " + style.dump());
  }
  c.style = it->second;
  const json& closed = at.member(value, "closed");
  if (!closed.is_boolean()) (at / "closed").fail("expected true or false");
  c.closed = closed.get<bool>();
  const json& points = at.member(value, "points");
  const std::size_t least = c.closed ? 3 : 2;
  if (!points.is_array() || points.size() < least || points.size() > kMaxContourPoints) {
    (at / "points").fail("expected an array of " + std::to_string(least) + " to 64 point names");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    c.points.push_back(knownPoint(points[i], at / "points" / std::to_string(i), face));
  }
  return c;
}

void readContours(const json& document, const JsonPath& root, FaceModel& face) {
  const JsonPath at = root / "contours";
  const json& contours = root.member(document, "contours");
  if (!contours.is_array() || contours.size() > kMaxContours) {
    at.fail("expected an array of at most 64 contours");
  }
  for (std::size_t i = 0; i < contours.size(); ++i) {
    face.contours.push_back(readContour(contours[i], at / std::to_string(i), face));
  }
  const auto heads = std::count_if(face.contours.begin(), face.contours.end(),
                                   [](const Contour& c) { return c.style == ContourStyle::kHead; });
  if (heads != 1)
    at.fail("expected exactly one contour of style head, found " + std::to_string(heads));
  std::stable_sort(face.contours.begin(), face.contours.end(),
                   [](const Contour& a, const Contour& b) { return a.style < b.style; });
}

void resolveFixedPoints(FaceModel& face) {
  for (const FapMotion& m : fapMotions()) {
    face.fapPoint[m.fap - 1] = m.kind == MotionKind::kUnsupported ? -1 : face.point(m.point);
  }
  for (int e = 0; e < 2; ++e) {
    const auto& n = kEyeNames[e];
    face.eyes[e] = {face.point(n[0]), face.point(n[1]), face.point(n[2]), face.point(n[3]),
                    face.point(n[4])};
  }
  for (int i = 0; i < 5; ++i) {
    face.mouth.innerTop[i] = face.point(kInnerTop[i]);
    face.mouth.innerBottom[i] = face.point(kInnerBottom[i]);
    face.mouth.outerTop[i] = face.point(kOuterTop[i]);
    face.mouth.outerBottom[i] = face.point(kOuterBottom[i]);
  }
  face.pivot = face.point("7.1");
}

}  // namespace

double Fapu::perUnit(FapUnit unit) const {
  switch (unit) {
    case FapUnit::kES:
      return es;
    case FapUnit::kENS:
      return ens;
    case FapUnit::kMNS:
      return mns;
    case FapUnit::kMW:
      return mw;
    case FapUnit::kIRISD:
      return irisd;
    case FapUnit::kAU:
      return 1e-5;
    case FapUnit::kNone:
      return 0;
  }
  return 0;
}

int FaceModel::point(std::string_view name) const {
  const auto it = index_.find(std::string(name));
  if (it == index_.end()) throw std::out_of_range("face model has no point " + std::string(name));
  return it->second;
}

FaceModel parseFaceModel(const json& document, const std::string& source) {
  const JsonPath root{source, ""};
  root.onlyKeys(document, {"version", "name", "comment", "points", "eyeball_radius", "pupil_radius",
                           "jaw", "contours"});
  root.requireVersion1(document);
  FaceModel face;
  face.source = source;
  if (document.contains("name")) {
    if (!document["name"].is_string()) (root / "name").fail("expected a string");
    face.name = document["name"].get<std::string>();
  }
  readPoints(document, root, face, face.index_);
  face.fapu = deriveFapu(face, root / "points");
  face.eyeballRadius = boundedNumber(document, root, "eyeball_radius", 1000, "1000");
  const double iris = face.fapu.irisd * 1024 / 2;
  face.pupilRadius = boundedNumber(document, root, "pupil_radius", iris,
                                   "the iris radius IRISD0 / 2 = " + std::to_string(iris));
  readJaw(document, root, face);
  readContours(document, root, face);
  resolveFixedPoints(face);
  return face;
}

FaceModel loadFaceModel(const std::string& path) {
  return parseFaceModel(readJsonFile(path), path);
}

const FaceModel& defaultFaceModel() {
  static const FaceModel face = parseFaceModel(parseJson(kDefaultFaceJson, "default face"),
                                               "default face (data/face/default_face.json)");
  return face;
}

}  // namespace facemote::preview
