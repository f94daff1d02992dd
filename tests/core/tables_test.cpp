// The default tables say what docs/tables.md says, the per-channel functions blend as the spec
// says, and every malformed table file is an InputError naming the file and the JSON path.
#include "core_cpu/tables.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "core_cpu/error.h"
#include "data/tables/default_constants_json.h"
#include "data/tables/default_primary_json.h"
#include "data/tables/default_secondary_json.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

using nlohmann::json;

TEST(Tables, DefaultsHoldTheDocumentedValues) {
  const Tables t = defaultTables();
  EXPECT_EQ(t.a[0], (ElementRow{1.00, 1.00, 0.70, 1.35, 1.15, 1.00, 1.20, 0.75}));  // open_jaw
  EXPECT_EQ(t.a[5], (ElementRow{0.80, 1.25, 0.95, 1.10, 1.10, 1.00, 0.85, 0.90}));  // eyelid
  // The one offset: Direct narrows the eyes at rest (docs/tables.md, "Space and gaze").
  EXPECT_EQ(t.b[5], (ElementRow{0, 128, 0, 0, 0, 0, 0, 0}));  // eyelid
  for (int i = 0; i < kPrimaryCount; ++i) {
    if (i != 5) {
      EXPECT_EQ(t.b[i], ElementRow{}) << i;
    }
    EXPECT_EQ(t.a[i][kQuick], 1.0) << i;  // Quick's lowering is eq. 3 itself
  }
  EXPECT_EQ(t.weights[40], (PrimaryWeights{0.4, 0, 0, 0, 0.4, 0, 0.2, 0}));  // lift_l_cheek
  EXPECT_EQ(t.constants.epsI0, 0.1);
  EXPECT_EQ(t.constants.sustainedK25, 12);
  EXPECT_EQ(t.constants.quickNMax, 3);
  EXPECT_EQ(t.constants.phaseCornerLips, std::numbers::pi / 2);
  EXPECT_EQ(t.constants.phaseCheeks, std::numbers::pi);
}

TEST(Tables, ChannelFunctionsMirrorAndBlend) {
  const Tables t = defaultTables();
  EXPECT_EQ(channelSlopes(t, 7), t.a[3]);  // stretch_r_cornerlip mirrors stretch_l_cornerlip
  EXPECT_EQ(channelPrimary(20), 5);        // close_t_r_eyelid
  EXPECT_EQ(&channelWeights(t, 42), &t.weights[40]);  // lift_r_cheek uses lift_l_cheek's row
  // lift_l_cheek at Strong: 1 + .4 (1.35 - 1) + .4 (1.20 - 1) + .2 (1.10 - 1); the blend of
  // deviations, summed in primary order, within a few ulps of the hand value.
  EXPECT_NEAR(channelSlopes(t, 41)[kStrong], 1.0 + 0.4 * 0.35 + 0.4 * 0.20 + 0.2 * 0.10, 1e-15);
  EXPECT_EQ(channelSlopes(t, 23), t.a[6]);  // yaw_l_eyeball follows the inner brow
  EXPECT_EQ(channelSlopes(t, 26), t.a[6]);  // pitch_r_eyeball: its left partner's row
  EXPECT_EQ(channelSlopes(t, 27), (ElementRow{1, 1, 1, 1, 1, 1, 1, 1}));  // thrust: none
  EXPECT_EQ(channelOffsets(t, 41), ElementRow{});
}

// A value an edit can set that is written as 1e400: valid JSON syntax, but no finite double.
constexpr const char* kOverflow = "__overflow__";

// Writes the default tables to a fresh directory, `edit` applied to file `name` first.
std::string tablesDirWith(const std::string& name, const std::function<void(json&)>& edit) {
  const std::string dir = test::tempDir();
  const std::pair<const char*, const char*> files[] = {{"primary.json", kDefault_primary_json},
                                                       {"secondary.json", kDefault_secondary_json},
                                                       {"constants.json", kDefault_constants_json}};
  for (auto [file, text] : files) {
    json doc = json::parse(text);
    if (name == file) edit(doc);
    std::string out = doc.dump(2);
    for (size_t at; (at = out.find("\"__overflow__\"")) != std::string::npos;) {
      out.replace(at, 14, "1e400");
    }
    std::ofstream(std::filesystem::path(dir) / file) << out;
  }
  return dir;
}

// loadTables fails with a message containing DIR/name and every fragment of `expected`.
void expectRejected(const std::string& name, const std::function<void(json&)>& edit,
                    const std::vector<std::string>& expected) {
  const std::string dir = tablesDirWith(name, edit);
  try {
    loadTables(dir);
    ADD_FAILURE() << name << ": accepted; expected " << expected[0];
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find((std::filesystem::path(dir) / name).string()), std::string::npos)
        << message;
    for (const std::string& part : expected) {
      EXPECT_NE(message.find(part), std::string::npos) << message << "\n  lacks: " << part;
    }
  }
}

TEST(Tables, DefaultsWrittenOutLoadBackEqual) {
  const Tables t = loadTables(tablesDirWith("", [](json&) {}));
  const Tables d = defaultTables();
  EXPECT_EQ(t.a, d.a);
  EXPECT_EQ(t.b, d.b);
  EXPECT_EQ(t.weights, d.weights);
}

TEST(Tables, MissingFileIsNamed) {
  const std::string dir = tablesDirWith("", [](json&) {});
  std::filesystem::remove(std::filesystem::path(dir) / "secondary.json");
  try {
    loadTables(dir);
    ADD_FAILURE() << "accepted a directory without secondary.json";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("secondary.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadTables(dir + "/nope"), InputError);
}

TEST(Tables, PrimaryRulesNameFileAndPath) {
  expectRejected("primary.json", [](json& d) { d["primaries"]["open_jaw"]["a"].erase(0); },
                 {"primaries.open_jaw.a: expected 8 numbers, found 7"});
  expectRejected("primary.json", [](json& d) { d["primaries"]["open_jaw"]["b"][2] = "x"; },
                 {"primaries.open_jaw.b.2", "expected a number"});
  expectRejected("primary.json", [](json& d) { d["primaries"]["open_jaw"]["a"][0] = kOverflow; },
                 {"not valid JSON", "overflow"});
  expectRejected("primary.json", [](json& d) { d["primaries"]["raise_l_l_eyebrow"] = json{}; },
                 {"primaries.raise_l_l_eyebrow: unknown FAP name"});
  expectRejected("primary.json",
                 [](json& d) { d["primaries"]["thrust_jaw"] = d["primaries"]["open_jaw"]; },
                 {"primaries.thrust_jaw: not a primary FAP"});
  expectRejected("primary.json", [](json& d) { d["primaries"].erase("squeeze_l_eyebrow"); },
                 {"primaries.squeeze_l_eyebrow: missing"});
  expectRejected("primary.json", [](json& d) { d["version"] = 2; }, {"version: expected 1"});
  expectRejected("primary.json", [](json& d) { d.erase("version"); }, {"version: missing"});
  expectRejected("primary.json", [](json& d) { std::swap(d["elements"][0], d["elements"][1]); },
                 {"elements: expected"});
}

TEST(Tables, SecondaryRulesNameFileAndPath) {
  expectRejected("secondary.json",
                 [](json& d) { d["secondaries"]["lift_r_cheek"] = json::object(); },
                 {"secondaries.lift_r_cheek: right-side FAP", "lift_l_cheek"});
  expectRejected("secondary.json", [](json& d) { d["secondaries"]["open_jaw"] = json::object(); },
                 {"secondaries.open_jaw: primary FAP"});
  expectRejected("secondary.json",
                 [](json& d) { d["secondaries"]["raise_tongue"] = json::object(); },
                 {"secondaries.raise_tongue: not a FAP the modifier acts on"});
  expectRejected("secondary.json", [](json& d) { d["secondaries"]["cheek"] = json::object(); },
                 {"secondaries.cheek: unknown FAP name"});
  expectRejected("secondary.json",
                 [](json& d) {
                   d["secondaries"]["thrust_jaw"] = {{"open_jaw", 1.2}, {"raise_b_midlip", -0.2}};
                 },
                 {"secondaries.thrust_jaw.raise_b_midlip: negative weight"});
  expectRejected("secondary.json",
                 [](json& d) { d["secondaries"]["thrust_jaw"]["open_jaw"] = 0.9; },
                 {"secondaries.thrust_jaw: weights sum to 0.9"});
  expectRejected("secondary.json",
                 [](json& d) {
                   d["secondaries"]["thrust_jaw"] = {{"shift_jaw", 1}};
                 },
                 {"secondaries.thrust_jaw.shift_jaw: not a primary FAP"});
  expectRejected("secondary.json", [](json& d) { d["secondaries"].erase("head_roll"); },
                 {"secondaries.head_roll: missing"});
  expectRejected("secondary.json",
                 [](json& d) { d["secondaries"]["shift_jaw"]["open_jaw"] = kOverflow; },
                 {"not valid JSON", "overflow"});
}

TEST(Tables, WeightSumToleranceIsOneInAMillion) {
  // 1 +- 1e-6 is accepted (decimal weights such as thirds), beyond is not.
  EXPECT_NO_THROW(loadTables(tablesDirWith("secondary.json", [](json& d) {
    d["secondaries"]["thrust_jaw"] = {{"open_jaw", 0.3333333}, {"raise_b_midlip", 0.6666666}};
  })));
  expectRejected("secondary.json",
                 [](json& d) { d["secondaries"]["thrust_jaw"]["open_jaw"] = 1.00001; },
                 {"weights sum to"});
}

TEST(Tables, ConstantsRulesNameFileAndPath) {
  expectRejected("constants.json", [](json& d) { d["k_alpha"] = 1.5; },
                 {"k_alpha: expected a value in"});
  expectRejected("constants.json", [](json& d) { d["quick_n_max"] = 0.5; }, {"quick_n_max"});
  expectRejected("constants.json", [](json& d) { d.erase("tau0_s"); }, {"tau0_s: missing"});
  expectRejected("constants.json", [](json& d) { d["window"] = 4; }, {"window: unknown key"});
  expectRejected("constants.json", [](json& d) { d["free_phase_pi"]["lips"] = 0; },
                 {"free_phase_pi.lips: unknown key"});
  expectRejected("constants.json", [](json& d) { d["version"] = "1"; }, {"version: expected 1"});
}

// Every constant and function value is bounded (docs/tables.md): the issue-8 values that used to
// fail mid-run (a slope or a Free phase of 1e308) are refused at load, naming file and path.
TEST(Tables, EveryValueHasADocumentedRange) {
  expectRejected("primary.json", [](json& d) { d["primaries"]["open_jaw"]["a"][3] = 1e308; },
                 {"primaries.open_jaw.a.3: expected a value in [0, 10], found 1e+308"});
  expectRejected("primary.json", [](json& d) { d["primaries"]["open_jaw"]["a"][3] = -0.5; },
                 {"primaries.open_jaw.a.3: expected a value in [0, 10]"});
  expectRejected("primary.json", [](json& d) { d["primaries"]["close_t_l_eyelid"]["b"][0] = 2e5; },
                 {"primaries.close_t_l_eyelid.b.0: expected a value in [-100000, 100000]"});
  expectRejected("constants.json", [](json& d) { d["free_phase_pi"]["brows"] = 1e308; },
                 {"free_phase_pi.brows: expected a value in [-2, 2], found 1e+308"});
  const std::pair<const char*, double> tooLarge[] = {
      {"tau0_s", 1.5},       {"sustained_k25", 1001},   {"quick_n_max", 101},
      {"free_amplitude", 5}, {"free_frequency_hz", 26}, {"eps_i0", 1.5}};
  for (const auto& constant : tooLarge) {
    expectRejected("constants.json", [&](json& d) { d[constant.first] = constant.second; },
                   {std::string(constant.first) + ": expected a value in ["});
  }
  // The bounds themselves are accepted.
  EXPECT_NO_THROW(loadTables(tablesDirWith("constants.json", [](json& d) {
    d["tau0_s"] = kMaxTau0S;
    d["sustained_k25"] = kMaxSustainedK25;
    d["free_amplitude"] = kMaxFreeAmplitude;
    d["free_frequency_hz"] = kMaxFreeFrequencyHz;
    d["free_phase_pi"]["cheeks"] = -2;
  })));
}

TEST(Tables, DuplicateKeysAreRefused) {
  const std::string dir = tablesDirWith("", [](json&) {});
  const std::string path = (std::filesystem::path(dir) / "constants.json").string();
  std::string text = json::parse(kDefault_constants_json).dump();
  text.insert(1, "\"eps_i0\": 0.5, ");
  std::ofstream(path) << text;
  try {
    loadTables(dir);
    ADD_FAILURE() << "accepted a duplicate key";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": duplicate key \"eps_i0\"");
  }
}

TEST(Tables, NotJsonIsNamed) {
  const std::string dir = tablesDirWith("", [](json&) {});
  std::ofstream(std::filesystem::path(dir) / "constants.json") << "{\"version\": 1,";
  EXPECT_THROW(loadTables(dir), InputError);
}

}  // namespace
}  // namespace facemote
