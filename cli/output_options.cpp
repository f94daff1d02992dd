#include "cli/output_options.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <utility>

#include "core_cpu/fap_io.h"
#include "core_cpu/resample.h"

namespace facemote::cli {

void FapFormatter::noteMisreadings(const Clip& clip, const std::string& source) {
  if (dialect_ != WriteDialect::kStandard) return;
  for (const Misreading& m : misreadings(clip)) {
    const std::lock_guard lock(saidMutex_);
    if (std::exchange(said_[m.kind], true)) continue;
    std::fprintf(stderr, "facemote: note: %s: %s; --dialect mpeg4 silences this\n", source.c_str(),
                 m.text.c_str());
  }
}

std::string FapFormatter::format(const Clip& clip, const std::string& source) {
  noteMisreadings(clip, source);
  if (dialect_ == WriteDialect::kGreta) return formatFap(clipForDialect(clip, dialect_, source));
  checkDialect(clip, dialect_, source);  // clipForDialect without its copy: nothing to drop
  return formatFap(clip);
}

// What misreadings and the dialects look at (fps, FAP 1/2) is the same in an output as in its
// input, so the input answers for it.
std::string FapFormatter::formatOutput(const Clip& input, std::span<const float> values,
                                       bool widened, const std::string& source) {
  noteMisreadings(input, source);
  if (dialect_ == WriteDialect::kGreta) {
    return formatOutputFap(clipForDialect(input, dialect_, source), values, widened);
  }
  checkDialect(input, dialect_, source);
  return formatOutputFap(input, values, widened);
}

void addDialectOption(CLI::App& cmd, WriteDialect& dialect) {
  cmd.add_option_function<std::string>(
      "--dialect",
      [&dialect](const std::string& text) { dialect = parseWriteDialect(text, "--dialect"); },
      "FAP files for mpeg4 (the standard), xface (integer fps) or greta (no FAP 1/2, 25 fps); "
      "default: mpeg4, saying on stderr what Xface or Greta would misread");
}

void addFpsOption(CLI::App& cmd, std::optional<double>& fps) {
  cmd.add_option("--fps", fps,
                 "Resample every input to this frame rate (1 to 1000) before modifying it; masks "
                 "follow the frames they come from");
}

Clip readClipAt(const std::string& path, const std::optional<double>& fps) {
  Clip clip = readFap(path);
  if (!fps) return clip;  // moved: `fps ? ... : clip` copied every clip's values
  return resampleClip(clip, *fps, path);
}

}  // namespace facemote::cli
