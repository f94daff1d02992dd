#include "core_cpu/json_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core_cpu/error.h"

namespace facemote {

using nlohmann::json;

namespace {

constexpr std::uintmax_t kMaxJsonBytes = 1 << 20;  // tables and ranges are a few KiB
constexpr std::size_t kMaxShownKey = 40;           // bytes of a key a message shows
constexpr std::size_t kMaxShownError = 200;        // bytes of the parser's own message

// `text` as a message shows it: at most `limit` bytes, control bytes and DEL as \xNN.
std::string shortened(std::string_view text, std::size_t limit) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c != 0x7f) {
      out += static_cast<char>(c);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
    }
  }
  return text.size() > limit ? out + "..." : out;
}

std::string joined(const std::vector<std::string>& components) {
  std::string path;
  for (const std::string& c : components) path += (path.empty() ? "" : ".") + c;
  return path;
}

// Builds the document as nlohmann's DOM parser does (iteratively: neither recurses), and
// refuses what that parser lets through: nesting deeper than kMaxJsonDepth, which comparing or
// printing a value would recurse through, and a key given twice, of which it keeps the last.
// (Its callback parser would do both, but rescans a container's siblings at every close.)
class GuardedBuilder final : public nlohmann::json_sax<json> {
 public:
  explicit GuardedBuilder(const std::string& source) : source_(source) {}
  json take() { return std::move(root_); }

  bool null() override { return put(nullptr); }
  bool boolean(bool v) override { return put(v); }
  bool number_integer(number_integer_t v) override { return put(v); }
  bool number_unsigned(number_unsigned_t v) override { return put(v); }
  bool number_float(number_float_t v, const string_t&) override { return put(v); }
  bool string(string_t& v) override { return put(std::move(v)); }
  bool binary(binary_t& v) override { return put(std::move(v)); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    if (open_.back()->contains(k)) fail("duplicate key \"" + shortened(k, kMaxShownKey) + "\"");
    key_ = std::move(k);
    return true;
  }

  bool parse_error(std::size_t, const std::string&,
                   const nlohmann::detail::exception& e) override {  // also 1e400 (overflow)
    throw InputError(source_, 0, "not valid JSON: " + shortened(e.what(), kMaxShownError));
  }

 private:
  // Adds `value` where the parser is: the root, the next array element or the current key.
  json* insert(json value) {
    if (open_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    json& parent = *open_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(value));
      return &parent.back();
    }
    return &(parent[key_] = std::move(value));
  }
  bool put(json value) {
    insert(std::move(value));
    return true;
  }
  bool open(json container) {
    if (open_.size() >= kMaxJsonDepth) {
      fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    if (!open_.empty()) {
      const json& parent = *open_.back();
      path_.push_back(parent.is_array() ? std::to_string(parent.size())
                                        : shortened(key_, kMaxShownKey));
    }
    open_.push_back(insert(std::move(container)));
    return true;
  }
  bool close() {
    open_.pop_back();
    if (!path_.empty()) path_.pop_back();
    return true;
  }
  // Fails at the innermost open container; its pointers into the document stay valid, since a
  // container only grows while it is the innermost one.
  [[noreturn]] void fail(const std::string& message) const {
    const std::string path = joined(path_);
    throw InputError(source_, 0, path.empty() ? message : path + ": " + message);
  }

  const std::string& source_;
  json root_;
  std::vector<json*> open_;        // the containers being filled, outermost first
  std::vector<std::string> path_;  // each open container's key or index in its parent
  std::string key_;                // the key the next value of the innermost object goes to
};

}  // namespace

nlohmann::json parseJson(const std::string& text, const std::string& source) {
  GuardedBuilder builder(source);
  json::sax_parse(text, &builder);
  return builder.take();
}

std::string readJsonText(const std::string& path) {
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
  return text.str();
}

nlohmann::json readJsonFile(const std::string& path) {
  return parseJson(readJsonText(path), path);
}

std::string excerpt(const nlohmann::json& value) {
  if (value.is_array()) return "an array of " + std::to_string(value.size()) + " values";
  if (value.is_object()) return "an object of " + std::to_string(value.size()) + " keys";
  if (value.is_string()) {
    return "\"" + shortened(value.get_ref<const std::string&>(), kMaxShownKey) + "\"";
  }
  return value.dump();  // a number, true, false or null: short, and never recursive
}

JsonPath JsonPath::operator/(const std::string& key) const {
  const std::string shown = shortened(key, kMaxShownKey);
  return {file, path.empty() ? shown : path + "." + shown};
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

double JsonPath::numberIn(const nlohmann::json& value, double lo, double hi) const {
  const double v = number(value);
  if (v < lo || v > hi) {
    char text[96];
    std::snprintf(text, sizeof text, "expected a value in [%g, %g], found %g", lo, hi, v);
    fail(text);
  }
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
  for (const auto& item : object.items()) {
    const std::string& key = item.key();  // clang 14 cannot capture a structured binding
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      (*this / key).fail("unknown key");
    }
  }
}

void JsonPath::requireVersion1(const nlohmann::json& document) const {
  const nlohmann::json& v = member(document, "version");
  if (!v.is_number_integer() || v.get<long long>() != 1) {
    (*this / "version").fail("expected 1, found " + excerpt(v));
  }
}

}  // namespace facemote
