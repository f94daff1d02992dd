// Reading the design options of design.h from their command-line text.
#include <charconv>
#include <cmath>
#include <string>

#include "core_cpu/design.h"
#include "core_cpu/effort.h"
#include "core_cpu/error.h"
#include "core_cpu/sweep_plan.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

std::string shortest(float value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, ec == std::errc() ? end : buffer);
}

// A parameter value as a float; -0 becomes 0 so that a fixed "-0" draws the same sets as "0".
float parseRangeEnd(std::string_view text, std::string_view option) {
  return static_cast<float>(parseEffortValue(text, option)) + 0.0f;
}

// A whole decimal number in [lo, hi], nothing else (no sign, no spaces).
std::uint64_t parseInteger(std::string_view text, std::string_view option, std::uint64_t lo,
                           std::uint64_t hi) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < lo ||
      value > hi) {
    throw InputError(std::string(option) + ": expected an integer from " + std::to_string(lo) +
                     " to " + std::to_string(hi) + ", got " + singleQuoted(text));
  }
  return value;
}

}  // namespace

std::string_view designName(DesignKind kind) {
  switch (kind) {
    case DesignKind::kSobol:
      return "sobol";
    case DesignKind::kLatinHypercube:
      return "lhs";
    case DesignKind::kUniform:
      return "uniform";
  }
  return "unknown";
}

DesignKind parseDesignKind(std::string_view text, std::string_view option) {
  for (DesignKind kind : {DesignKind::kSobol, DesignKind::kLatinHypercube, DesignKind::kUniform}) {
    if (text == designName(kind)) return kind;
  }
  throw InputError(std::string(option) + ": expected sobol, lhs or uniform, got " +
                   singleQuoted(text));
}

ParameterRange parseParameterRange(std::string_view text, std::string_view option) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    const float value = parseRangeEnd(text, option);
    return {value, value};
  }
  if (text.find(':', colon + 1) != std::string_view::npos) {
    throw InputError(std::string(option) + ": expected LO:HI or a single value, got " +
                     singleQuoted(text));
  }
  const ParameterRange range{parseRangeEnd(text.substr(0, colon), option),
                             parseRangeEnd(text.substr(colon + 1), option)};
  if (range.lo > range.hi) {
    throw InputError(std::string(option) + ": " + singleQuoted(text) + " has LO greater than HI");
  }
  return range;
}

void validateRange(const ParameterRange& range, std::string_view option) {
  const std::string text = shortest(range.lo) + ":" + shortest(range.hi);
  if (!(range.lo >= -1 && range.hi <= 1)) {  // also refuses NaN
    throw InputError(std::string(option) + ": " + singleQuoted(text) + " is outside [-1, 1]");
  }
  if (range.lo > range.hi) {
    throw InputError(std::string(option) + ": " + singleQuoted(text) + " has LO greater than HI");
  }
}

std::size_t parseDesignCount(std::string_view text, std::string_view option) {
  return static_cast<std::size_t>(parseInteger(text, option, 1, kMaxDesignSets));
}

std::uint64_t parseDesignSeed(std::string_view text, std::string_view option) {
  return parseInteger(text, option, 0, UINT64_MAX);
}

}  // namespace facemote
