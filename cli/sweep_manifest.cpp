#include "cli/sweep_manifest.h"

#include <charconv>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace facemote::cli {

double shortestDecimal(float value) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text - 1, value);
  *end = '\0';
  return std::strtod(text, nullptr);
}

std::string manifestLine(const ManifestEntry& entry) {
  const nlohmann::ordered_json line{{"job", entry.job},
                                    {"clip", entry.clip},
                                    {"space", shortestDecimal(entry.effort.space)},
                                    {"weight", shortestDecimal(entry.effort.weight)},
                                    {"time", shortestDecimal(entry.effort.time)},
                                    {"flow", shortestDecimal(entry.effort.flow)},
                                    {"output", entry.output},
                                    {"hash", entry.hash},
                                    {"frames", entry.frames},
                                    {"backend", entry.backend}};
  // Invalid UTF-8 in a path is replaced rather than refused: the line must still be written.
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace facemote::cli
