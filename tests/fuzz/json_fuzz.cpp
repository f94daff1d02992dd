// libFuzzer target: the JSON loaders take any bytes without crashing, and refuse what they refuse
// with an InputError (exit 2 in the CLI), never another exception. Each input is tried as a
// ranges document and as each of the three table documents (the other two the defaults); a
// ranges document that parses survives formatRanges and parsing again unchanged.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core_cpu/error.h"
#include "core_cpu/ranges.h"
#include "core_cpu/tables.h"
#include "data/tables/default_constants_json.h"
#include "data/tables/default_primary_json.h"
#include "data/tables/default_secondary_json.h"

namespace {

using namespace facemote;

void requireSameRanges(const Ranges& a, const Ranges& b) {
  if (a.caricature != b.caricature || a.range != b.range) {
    std::fprintf(stderr, "ranges changed through formatRanges and parseRanges\n");
    std::abort();
  }
}

void tryRanges(const std::string& text) {
  try {
    const Ranges ranges = parseRanges(text, "input");
    requireSameRanges(ranges, parseRanges(formatRanges(ranges), "formatted"));
  } catch (const InputError&) {
  }
}

void tryTables(const std::string& primary, const std::string& secondary,
               const std::string& constants) {
  try {
    parseTables(primary, "primary", secondary, "secondary", constants, "constants");
  } catch (const InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tryRanges(text);
  tryTables(text, kDefault_secondary_json, kDefault_constants_json);
  tryTables(kDefault_primary_json, text, kDefault_constants_json);
  tryTables(kDefault_primary_json, kDefault_secondary_json, text);
  return 0;
}
