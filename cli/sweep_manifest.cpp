#include "sweep_manifest.h"

#include <xxhash.h>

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

std::string contentHash(std::string_view bytes) {
  XXH128_canonical_t canonical;
  XXH128_canonicalFromHash(&canonical, XXH3_128bits(bytes.data(), bytes.size()));
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hash = "xxh3-128:";
  for (unsigned char byte : canonical.digest) {
    hash += kHex[byte >> 4];
    hash += kHex[byte & 15];
  }
  return hash;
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
