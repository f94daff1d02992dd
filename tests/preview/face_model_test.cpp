// Face models: the default one and its FAPUs; bad models refused with the file, the JSON path and
// what was expected.
#include "preview/face_model.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core_cpu/json_file.h"
#include "data/face/default_face_json.h"
#include "tests/core/error_support.h"
#include "tests/test_data.h"

namespace facemote::preview {
namespace {

using nlohmann::json;

json defaultDocument() {
  return json::parse(kDefaultFaceJson);
}

// The InputError message parsing `doc` gives, or "".
std::string errorOf(const json& doc) {
  return test::inputErrorOf([&] { parseFaceModel(doc, "face.json"); });
}

TEST(FaceModel, DefaultFaceHasTheStandardsFapus) {
  const FaceModel& face = defaultFaceModel();
  auto p = [&](const char* name) { return face.neutral[face.point(name)]; };
  EXPECT_DOUBLE_EQ(face.fapu.es * 1024, p("3.5").x - p("3.6").x);
  EXPECT_DOUBLE_EQ(face.fapu.ens * 1024, p("3.5").y - p("9.15").y);
  EXPECT_DOUBLE_EQ(face.fapu.mns * 1024, p("9.15").y - p("2.2").y);
  EXPECT_DOUBLE_EQ(face.fapu.mw * 1024, p("8.3").x - p("8.4").x);
  EXPECT_DOUBLE_EQ(face.fapu.irisd * 1024, p("3.1").y - p("3.3").y);
  EXPECT_DOUBLE_EQ(face.fapu.perUnit(FapUnit::kAU), 1e-5);
  // Plausible for an adult face in mm.
  EXPECT_GT(face.fapu.es * 1024, 50);
  EXPECT_LT(face.fapu.es * 1024, 80);
  EXPECT_EQ(face.pointNames[face.pivot], "7.1");
}

TEST(FaceModel, AFileReadsLikeTheEmbeddedText) {
  const std::string dir = test::tempDir();
  std::ofstream(dir + "/face.json") << kDefaultFaceJson;
  const FaceModel face = loadFaceModel(dir + "/face.json");
  EXPECT_EQ(face.neutral, defaultFaceModel().neutral);
  EXPECT_EQ(face.contours.size(), defaultFaceModel().contours.size());
}

TEST(FaceModel, ContoursAreDrawnEarsFirstBrowsLast) {
  const auto& c = defaultFaceModel().contours;
  for (size_t i = 1; i < c.size(); ++i) EXPECT_LE(c[i - 1].style, c[i].style);
}

struct BadCase {
  const char* what;
  std::function<void(json&)> change;
  const char* message;
};

TEST(FaceModel, BadModelsNameThePathAndWhatWasExpected) {
  const std::vector<BadCase> cases{
      {"missing point", [](json& d) { d["points"].erase("2.1"); },
       "face.json: points: missing feature point 2.1 (FAP 3 open_jaw moves it)"},
      {"missing eye corner", [](json& d) { d["points"].erase("3.7"); },
       "face.json: points: missing feature point 3.7 (the eyes are drawn from it)"},
      {"coordinate", [](json& d) { d["points"]["2.1"][1] = "x"; },
       "face.json: points.2.1.1: expected a number, found string"},
      {"two coordinates",
       [](json& d) {
         d["points"]["2.1"] = {1, 2};
       },
       "face.json: points.2.1: expected [x, y, z], found array"},
      {"huge coordinate", [](json& d) { d["points"]["2.1"][0] = 1e9; },
       "face.json: points.2.1.0: expected |v| <= 10000"},
      {"bad name",
       [](json& d) {
         d["points"]["Chin!"] = {0, 0, 0};
       },
       "face.json: points.Chin!: expected a feature point name"},
      {"lids upside down", [](json& d) { d["points"]["3.1"][1] = -9; },
       "face.json: points: expected IRISD0 = 3.1.y - 3.3.y (iris diameter, the eyelids' "
       "separation) > 0, found -3.5"},
      {"mouth width", [](json& d) { d["points"]["8.3"][0] = -30; },
       "face.json: points: expected MW0 = 8.3.x - 8.4.x (mouth width) > 0"},
      {"style", [](json& d) { d["contours"][0]["style"] = "tattoo"; },
       "face.json: contours.0.style: expected one of ear, head, hair, crease, nose, brow; found "
       "\"tattoo\""},
      {"contour point", [](json& d) { d["contours"][1]["points"][2] = "99.9"; },
       "face.json: contours.1.points.2: unknown feature point \"99.9\" (not in points)"},
      {"short loop",
       [](json& d) {
         d["contours"][0]["points"] = {"2.1", "2.2"};
       },
       "face.json: contours.0.points: expected an array of 3 to 64 point names"},
      {"no head", [](json& d) { d["contours"][2]["style"] = "ear"; },
       "face.json: contours: expected exactly one contour of style head, found 0"},
      {"jaw weight", [](json& d) { d["jaw"]["2.3"] = 2; },
       "face.json: jaw.2.3: expected a weight in [0, 1]"},
      {"jaw itself", [](json& d) { d["jaw"]["2.1"] = 1; }, "face.json: jaw.2.1: is the jaw itself"},
      {"pupil", [](json& d) { d["pupil_radius"] = 6; },
       "face.json: pupil_radius: expected a number > 0 and < the iris radius"},
      {"eyeball", [](json& d) { d["eyeball_radius"] = 0; },
       "face.json: eyeball_radius: expected a number > 0 and < 1000"},
      {"version", [](json& d) { d["version"] = 2; }, "face.json: version: expected 1, found 2"},
      {"unknown key", [](json& d) { d["colour"] = "red"; }, "face.json: colour: unknown key"},
      {"contour key", [](json& d) { d["contours"][0]["width"] = 3; },
       "face.json: contours.0.width: unknown key"},
  };
  for (const BadCase& c : cases) {
    json doc = defaultDocument();
    c.change(doc);
    const std::string message = errorOf(doc);
    EXPECT_NE(message.find(c.message), std::string::npos)
        << c.what << ": got '" << message << "', expected it to contain '" << c.message << "'";
  }
}

TEST(FaceModel, TooManyPointsAreRefused) {
  json doc = defaultDocument();
  for (int i = 0; i < 300; ++i) doc["points"]["extra_" + std::to_string(i)] = {0, 0, 0};
  EXPECT_NE(errorOf(doc).find("face.json: points: expected at most 256 points"), std::string::npos);
}

TEST(FaceModel, FilesThatAreNotFaceModels) {
  const std::string dir = test::tempDir();
  std::ofstream(dir + "/broken.json") << "{ \"version\": 1,";
  EXPECT_NE(test::inputErrorOf([&] {
              loadFaceModel(dir + "/broken.json");
            }).find(dir + "/broken.json: not valid JSON"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf([&] {
              loadFaceModel(dir + "/missing.json");
            }).find(dir + "/missing.json: no such file"),
            std::string::npos);
}

}  // namespace
}  // namespace facemote::preview
