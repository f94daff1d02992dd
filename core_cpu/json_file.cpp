#include "core_cpu/json_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core_cpu/error.h"

namespace facemote {

namespace {
constexpr std::uintmax_t kMaxJsonBytes = 1 << 20;  // tables and ranges are a few KiB
}  // namespace

nlohmann::json parseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range on 1e400
    throw InputError(source, 0, std::string("not valid JSON: ") + e.what());
  }
}

nlohmann::json readJsonFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "no such file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, 0, "cannot read: " + ec.message());
  if (size > kMaxJsonBytes) {
    throw InputError(path, 0, "too large (" + std::to_string(size) + " bytes; at most 1 MiB)");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(path, 0, "cannot read");
  return parseJson(text.str(), path);
}

JsonPath JsonPath::operator/(const std::string& key) const {
  return {file, path.empty() ? key : path + "." + key};
}

void JsonPath::fail(const std::string& message) const {
  throw InputError(file, 0, path.empty() ? message : path + ": " + message);
}

double JsonPath::number(const nlohmann::json& value) const {
  if (!value.is_number()) fail("expected a number, found " + std::string(value.type_name()));
  const double v = value.get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

const nlohmann::json& JsonPath::member(const nlohmann::json& object, const std::string& key) const {
  requireObject(object);
  auto it = object.find(key);
  if (it == object.end()) (*this / key).fail("missing");
  return *it;
}

void JsonPath::requireObject(const nlohmann::json& value) const {
  if (!value.is_object()) fail("expected an object, found " + std::string(value.type_name()));
}

void JsonPath::onlyKeys(const nlohmann::json& object,
                        std::initializer_list<const char*> allowed) const {
  requireObject(object);
  for (const auto& [key, value] : object.items()) {
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      (*this / key).fail("unknown key");
    }
  }
}

void JsonPath::requireVersion1(const nlohmann::json& document) const {
  const nlohmann::json& v = member(document, "version");
  if (!v.is_number_integer() || v.get<long long>() != 1) {
    (*this / "version").fail("expected 1, found " + v.dump());
  }
}

}  // namespace facemote
