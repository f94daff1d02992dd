#pragma once
// Reading the small JSON files facemote takes as input (tables, ranges), with errors that name the
// file and the JSON path of the offending value.
#include <string>

#include <nlohmann/json.hpp>

namespace facemote {

// Reads and parses `path` (at most 1 MiB). Throws InputError naming the file when it is missing,
// too large or not valid JSON.
nlohmann::json readJsonFile(const std::string& path);
// Parses `text`; `source` names it in errors.
nlohmann::json parseJson(const std::string& text, const std::string& source);

// A location inside one JSON document, for errors such as
// "tables/primary.json: primaries.open_jaw.a: expected 8 numbers, found 7".
struct JsonPath {
  std::string file;
  std::string path;  // dotted, "" for the document itself
  JsonPath operator/(const std::string& key) const;
  // Throws InputError("FILE: PATH: message").
  [[noreturn]] void fail(const std::string& message) const;
  // The value as a finite number; fails otherwise.
  double number(const nlohmann::json& value) const;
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
