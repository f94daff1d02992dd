#pragma once
// Reading the small JSON files facemote takes as input (tables, ranges), with errors that name the
// file and the JSON path of the offending value.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace facemote {

// The deepest nesting of arrays and objects a document may have (tables and ranges nest 4 deep).
inline constexpr std::size_t kMaxJsonDepth = 32;

// Reads and parses `path` (at most 1 MiB). Throws InputError naming the file when it is missing,
// too large or not valid JSON.
nlohmann::json readJsonFile(const std::string& path);
// The bytes of `path` as readJsonFile reads them (at most 1 MiB), unparsed: for content hashes.
std::string readJsonText(const std::string& path);
// Parses `text`; `source` names it in errors. Refuses nesting deeper than kMaxJsonDepth and a key
// given twice in one object, naming the path ("FILE: ranges: duplicate key \"open_jaw\"").
nlohmann::json parseJson(const std::string& text, const std::string& source);
// A value as a message shows it, in bounded length: a number, boolean or null as JSON, a string
// quoted and shortened, an array or object by its size ("an array of 3 values"). Never recursive.
std::string excerpt(const nlohmann::json& value);

// A location inside one JSON document, for errors such as
// "tables/primary.json: primaries.open_jaw.a: expected 8 numbers, found 7".
struct JsonPath {
  std::string file;
  std::string path;  // dotted, "" for the document itself
  // The path one level down; a long key is shortened and control bytes escaped, so that a
  // message stays short whatever the document holds.
  JsonPath operator/(const std::string& key) const;
  // Throws InputError("FILE: PATH: message").
  [[noreturn]] void fail(const std::string& message) const;
  // The value as a finite number; fails otherwise.
  double number(const nlohmann::json& value) const;
  // The value as a number in [lo, hi]; fails otherwise ("expected a value in [0, 1], found 2").
  double numberIn(const nlohmann::json& value, double lo, double hi) const;
  // The object's member `key`; fails when `object` is not an object or lacks it.
  const nlohmann::json& member(const nlohmann::json& object, const std::string& key) const;
  // Fails unless `value` is a JSON object.
  void requireObject(const nlohmann::json& value) const;
  // Fails unless `object` is an object whose keys are all in `allowed`.
  void onlyKeys(const nlohmann::json& object, std::initializer_list<const char*> allowed) const;
  // Fails unless the document's "version" is the integer 1.
  void requireVersion1(const nlohmann::json& document) const;
};

}  // namespace facemote
