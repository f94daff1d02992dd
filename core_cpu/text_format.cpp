#include "core_cpu/text_format.h"

#include <cstdio>

namespace facemote {

std::string countText(std::size_t count, std::string_view noun, std::string_view plural) {
  std::string text = std::to_string(count) + " ";
  if (count == 1) return text + std::string(noun);
  return text + (plural.empty() ? std::string(noun) + "s" : std::string(plural));
}

std::string numberText(double value, int digits) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, value == 0 ? 0.0 : value);  // no "-0"
  return text;
}

std::string singleQuoted(std::string_view text) {
  return "'" + std::string(text) + "'";
}

}  // namespace facemote
