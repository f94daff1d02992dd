// Hostile JSON input (docs/tables.md, "What a file may hold"): deep nesting, duplicate keys and
// huge keys or strings are refused with short messages naming the file and the JSON path, and
// nothing recurses through the document.
#include "core_cpu/json_file.h"

#include <gtest/gtest.h>

#include <string>

#include "core_cpu/error.h"
#include "core_cpu/ranges.h"

namespace facemote {
namespace {

// The message of the InputError parseJson (or `parse`) throws for `text`; "" if it accepts it.
template <typename Parse>
std::string refusal(const std::string& text, Parse parse) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string jsonRefusal(const std::string& text) {
  return refusal(text, [](const std::string& t) { parseJson(t, "doc.json"); });
}

std::string nested(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST(JsonFile, NestingIsBoundedWhileParsing) {
  EXPECT_EQ(jsonRefusal(nested(kMaxJsonDepth)), "");
  // The innermost open array is element 0 of element 0 ... of the root: kMaxJsonDepth - 1 indices.
  std::string path = "0";
  for (std::size_t level = 2; level < kMaxJsonDepth; ++level) path += ".0";
  EXPECT_EQ(jsonRefusal(nested(kMaxJsonDepth + 1)),
            "doc.json: " + path + ": nested deeper than 32 levels");
  // 50,000 levels (the crash of issue 8, through a message that printed the value).
  const std::string deep = "{\"version\": " + nested(50'000) + ", \"ranges\": {}}";
  const std::string message = refusal(deep, [](const std::string& t) { parseRanges(t, "r.json"); });
  EXPECT_NE(message.find("r.json: version.0.0"), std::string::npos) << message;
  EXPECT_NE(message.find("nested deeper than 32 levels"), std::string::npos) << message;
}

TEST(JsonFile, DuplicateKeysAreNamedWithTheirPath) {
  EXPECT_EQ(jsonRefusal(R"({"version": 1, "version": 1})"), "doc.json: duplicate key \"version\"");
  EXPECT_EQ(jsonRefusal(R"({"ranges": {"open_jaw": [0, 1], "open_jaw": [0, 2]}})"),
            "doc.json: ranges: duplicate key \"open_jaw\"");
  EXPECT_EQ(jsonRefusal(R"({"rows": [{"a": 1}, {"b": 1, "b": 2}]})"),
            "doc.json: rows.1: duplicate key \"b\"");
  // The same key spelled with an escape is the same key.
  EXPECT_EQ(jsonRefusal(R"({"a": 1, "\u0061": 2})"), "doc.json: duplicate key \"a\"");
  EXPECT_EQ(jsonRefusal(R"([{"a": 1}, {"a": 1}])"), "");  // equal keys in different objects
}

TEST(JsonFile, MessagesStayShortWhateverTheDocumentHolds) {
  const std::string big(100'000, 'x');
  const auto ranges = [](const std::string& t) { parseRanges(t, "r.json"); };
  const std::string unknown =
      refusal(R"({"version": 1, "ranges": {")" + big + R"(": [0, 1]}})", ranges);
  EXPECT_NE(unknown.find("r.json: ranges.xxxx"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("...: unknown FAP name"), std::string::npos) << unknown;
  EXPECT_LT(unknown.size(), 200u);
  const std::string version = refusal(R"({"version": ")" + big + R"(", "ranges": {}})", ranges);
  EXPECT_NE(version.find("version: expected 1, found \"xxx"), std::string::npos) << version;
  EXPECT_LT(version.size(), 200u);
  const std::string range =
      refusal(R"({"version": 1, "ranges": {"open_jaw": [)" + nested(20) + "]}}", ranges);
  EXPECT_NE(range.find("ranges.open_jaw: expected [lo, hi], found an array of 1 values"),
            std::string::npos)
      << range;
  const std::string syntax = jsonRefusal("[\"" + big);  // an unterminated string
  EXPECT_NE(syntax.find("doc.json: not valid JSON"), std::string::npos) << syntax;
  EXPECT_LT(syntax.size(), 300u);
  const std::string control = jsonRefusal("{\"a\\nb\": 1, \"a\\nb\": 2}");
  EXPECT_EQ(control, "doc.json: duplicate key \"a\\x0ab\"");  // no raw newline in a message
}

TEST(JsonFile, ExcerptIsBounded) {
  EXPECT_EQ(excerpt(nlohmann::json(2.5)), "2.5");
  EXPECT_EQ(excerpt(nlohmann::json::parse("[1, [2], {}]")), "an array of 3 values");
  EXPECT_EQ(excerpt(nlohmann::json::parse(R"({"a": 1})")), "an object of 1 keys");
  EXPECT_EQ(excerpt(nlohmann::json(std::string(50, 'y'))), "\"" + std::string(40, 'y') + "...\"");
}

}  // namespace
}  // namespace facemote
