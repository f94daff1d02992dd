#include "core_cpu/tables.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core_cpu/error.h"
#include "core_cpu/json_file.h"
#include "core_cpu/text_format.h"
#include "data/tables/default_constants_json.h"
#include "data/tables/default_primary_json.h"
#include "data/tables/default_secondary_json.h"

namespace facemote {

using nlohmann::json;

namespace {

constexpr std::array<const char*, kElementCount> kElementNames{
    "indirect", "direct", "light", "strong", "sustained", "quick", "free", "bound"};
constexpr double kWeightSumTolerance = 1e-6;

ElementRow parseRow(const json& value, const JsonPath& at, double lo, double hi) {
  if (!value.is_array()) at.fail("expected 8 numbers, found " + std::string(value.type_name()));
  if (value.size() != kElementCount) {
    at.fail("expected 8 numbers, found " + std::to_string(value.size()));
  }
  ElementRow row{};
  for (int k = 0; k < kElementCount; ++k)
    row[k] = (at / std::to_string(k)).numberIn(value[k], lo, hi);
  return row;
}

// The FAP called `name` (the error names the key's path).
int fapNamed(const std::string& name, const JsonPath& at) {
  const auto fap = fapByName(name);
  if (!fap) at.fail("unknown FAP name");
  return *fap;
}

void checkElementOrder(const json& elements, const JsonPath& at) {
  json expected = json::array();
  for (const char* n : kElementNames) expected.push_back(n);
  if (elements != expected) at.fail("expected " + expected.dump() + " (the order of a and b)");
}

void parsePrimary(const json& doc, const JsonPath& root, Tables& tables) {
  root.onlyKeys(doc, {"version", "elements", "primaries"});
  root.requireVersion1(doc);
  checkElementOrder(root.member(doc, "elements"), root / "elements");
  const JsonPath at = root / "primaries";
  const json& primaries = root.member(doc, "primaries");
  at.requireObject(primaries);
  for (const auto& [name, row] : primaries.items()) {
    const JsonPath rowAt = at / name;
    if (fapInfo(fapNamed(name, rowAt)).primary < 0) {
      rowAt.fail("not a primary FAP; its weights belong in secondary.json");
    }
  }
  for (int i = 0; i < kPrimaryCount; ++i) {
    const std::string name(fapInfo(primaryFap(i)).name);
    const json& row = at.member(primaries, name);
    (at / name).onlyKeys(row, {"a", "b"});
    tables.a[i] = parseRow((at / name).member(row, "a"), at / name / "a", 0, kMaxSlope);
    tables.b[i] = parseRow((at / name).member(row, "b"), at / name / "b", -kMaxOffset, kMaxOffset);
  }
}

PrimaryWeights parseWeights(const json& row, const JsonPath& at) {
  if (!row.is_object())
    at.fail("expected an object of weights, found " + std::string(row.type_name()));
  PrimaryWeights w{};
  double sum = 0;
  for (const auto& [name, value] : row.items()) {
    const JsonPath wAt = at / name;
    const int i = fapInfo(fapNamed(name, wAt)).primary;
    if (i < 0) wAt.fail("not a primary FAP; weights are over the 8 primaries");
    w[i] = wAt.number(value);
    if (w[i] < 0) wAt.fail("negative weight");
    sum += w[i];
  }
  if (!row.empty() && std::abs(sum - 1.0) > kWeightSumTolerance) {
    at.fail("weights sum to " + numberText(sum, 9) + ", expected 1 (or no weights)");
  }
  return w;
}

void checkSecondaryKey(int fap, const JsonPath& at) {
  const FapInfo& info = fapInfo(fap);
  if (!info.affected) at.fail("not a FAP the modifier acts on (docs/algorithm.md)");
  if (info.side == Side::kRight) {
    at.fail("right-side FAP; it mirrors its left partner " +
            std::string(fapInfo(info.mirror).name));
  }
  if (info.primary >= 0) at.fail("primary FAP; its function is in primary.json");
}

void parseSecondary(const json& doc, const JsonPath& root, Tables& tables) {
  root.onlyKeys(doc, {"version", "secondaries"});
  root.requireVersion1(doc);
  const JsonPath at = root / "secondaries";
  const json& rows = root.member(doc, "secondaries");
  at.requireObject(rows);
  for (const auto& [name, row] : rows.items()) {
    const int fap = fapNamed(name, at / name);
    checkSecondaryKey(fap, at / name);
    tables.weights[fap - 1] = parseWeights(row, at / name);
  }
  for (const FapInfo& f : fapTable()) {
    if (f.affected && f.side != Side::kRight && f.primary < 0 && !rows.contains(f.name)) {
      (at / std::string(f.name)).fail("missing (give {} for no weights)");
    }
  }
}

double boundedConstant(const json& doc, const JsonPath& root, const char* key, double lo,
                       double hi) {
  return (root / key).numberIn(root.member(doc, key), lo, hi);
}

double phase(const json& phases, const JsonPath& at, const char* key) {
  return std::numbers::pi * (at / key).numberIn(at.member(phases, key), -2, 2);
}

void parseConstants(const json& doc, const JsonPath& root, Tables& tables) {
  root.onlyKeys(doc, {"version", "eps_i0", "tau0_s", "k_alpha", "k_beta", "sustained_k25",
                      "quick_n_max", "free_amplitude", "free_frequency_hz", "free_phase_pi"});
  root.requireVersion1(doc);
  // The ranges of docs/tables.md: each keeps its meaning and the work it sets bounded.
  Constants& c = tables.constants;
  c.epsI0 = boundedConstant(doc, root, "eps_i0", 0, 1);
  c.tau0S = boundedConstant(doc, root, "tau0_s", 0, kMaxTau0S);
  c.kAlpha = boundedConstant(doc, root, "k_alpha", 0, 1);  // keeps alpha >= 0
  c.kBeta = boundedConstant(doc, root, "k_beta", 0, 1);    // keeps beta >= 0
  c.sustainedK25 = boundedConstant(doc, root, "sustained_k25", 0, kMaxSustainedK25);
  c.quickNMax = boundedConstant(doc, root, "quick_n_max", 1, kMaxQuickNMax);
  c.freeAmplitude = boundedConstant(doc, root, "free_amplitude", 0, kMaxFreeAmplitude);
  c.freeFrequencyHz = boundedConstant(doc, root, "free_frequency_hz", 0, kMaxFreeFrequencyHz);
  const JsonPath ph = root / "free_phase_pi";
  const json& phases = root.member(doc, "free_phase_pi");
  ph.onlyKeys(phases, {"brows", "corner_lips", "cheeks"});
  c.phaseBrows = phase(phases, ph, "brows");
  c.phaseCornerLips = phase(phases, ph, "corner_lips");
  c.phaseCheeks = phase(phases, ph, "cheeks");
}

Tables tablesFromJson(const json& primary, const std::string& primarySource, const json& secondary,
                      const std::string& secondarySource, const json& constants,
                      const std::string& constantsSource) {
  Tables tables;
  parsePrimary(primary, JsonPath{primarySource, ""}, tables);
  parseSecondary(secondary, JsonPath{secondarySource, ""}, tables);
  parseConstants(constants, JsonPath{constantsSource, ""}, tables);
  return tables;
}

}  // namespace

Tables parseTables(const std::string& primaryText, const std::string& primarySource,
                   const std::string& secondaryText, const std::string& secondarySource,
                   const std::string& constantsText, const std::string& constantsSource) {
  Tables tables = tablesFromJson(parseJson(primaryText, primarySource), primarySource,
                                 parseJson(secondaryText, secondarySource), secondarySource,
                                 parseJson(constantsText, constantsSource), constantsSource);
  tables.source = "the tables of " + primarySource;
  return tables;
}

Tables defaultTables() {
  Tables tables =
      parseTables(kDefault_primary_json, "default primary.json", kDefault_secondary_json,
                  "default secondary.json", kDefault_constants_json, "default constants.json");
  tables.source = "the default tables";
  return tables;
}

Tables loadTables(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir, 0, "not a directory of tables");
  const auto [p, s, c] = tableFiles(dir);
  Tables tables = tablesFromJson(readJsonFile(p), p, readJsonFile(s), s, readJsonFile(c), c);
  tables.source = "the tables in " + dir;
  return tables;
}

std::array<std::string, 3> tableFiles(const std::string& dir) {
  const auto file = [&](const char* name) { return (std::filesystem::path(dir) / name).string(); };
  return {file("primary.json"), file("secondary.json"), file("constants.json")};
}

int functionFap(int fap) {
  const FapInfo& info = fapInfo(fap);
  return info.side == Side::kRight ? info.mirror : fap;
}

int channelPrimary(int fap) {
  return fapInfo(functionFap(fap)).primary;
}

const PrimaryWeights& channelWeights(const Tables& tables, int fap) {
  return tables.weights[functionFap(fap) - 1];
}

ElementRow channelSlopes(const Tables& tables, int fap) {
  const int primary = channelPrimary(fap);
  if (primary >= 0) return tables.a[primary];
  const PrimaryWeights& w = channelWeights(tables, fap);
  ElementRow slopes{};
  for (int k = 0; k < kElementCount; ++k) {
    double deviation = 0;
    for (int i = 0; i < kPrimaryCount; ++i) deviation += w[i] * (tables.a[i][k] - 1.0);
    slopes[k] = 1.0 + deviation;
  }
  return slopes;
}

ElementRow channelOffsets(const Tables& tables, int fap) {
  const int primary = channelPrimary(fap);
  if (primary >= 0) return tables.b[primary];
  const PrimaryWeights& w = channelWeights(tables, fap);
  ElementRow offsets{};
  for (int k = 0; k < kElementCount; ++k) {
    for (int i = 0; i < kPrimaryCount; ++i) offsets[k] += w[i] * tables.b[i][k];
  }
  return offsets;
}

}  // namespace facemote
