#pragma once
// What the commands that write FAP files share: `--dialect mpeg4|xface|greta` and the formatter
// they write through (it adapts each clip to the dialect and, without --dialect, says on stderr,
// once a command, each thing a known player would misread: docs/fap-format.md, "Dialects
// written"), and `--fps F` (apply, sweep: the inputs resampled before they are modified).
#include <array>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include "core_cpu/clip.h"
#include "core_cpu/fap_dialect.h"

namespace CLI {
class App;
}

namespace facemote::cli {

// Formats clips for one dialect; one per command, safe from many threads at once.
class FapFormatter {
 public:
  explicit FapFormatter(WriteDialect dialect = WriteDialect::kStandard) : dialect_(dialect) {}
  // formatFap of clipForDialect(clip); `source` names the clip's input in errors and warnings.
  std::string format(const Clip& clip, const std::string& source);
  // The same text for a backend's output of `input` given by its values alone (formatOutputFap:
  // with `widened`, its widened masks' text), without an output clip.
  std::string formatOutput(const Clip& input, std::span<const float> values, bool widened,
                           const std::string& source);

 private:
  // Says each thing a known player would misread in `clip` once a command (standard dialect).
  void noteMisreadings(const Clip& clip, const std::string& source);

  WriteDialect dialect_;
  std::mutex saidMutex_;
  std::array<bool, 3> said_{};  // per Misreading::Kind
};

// Adds --dialect to `cmd`, filling `dialect` (which must outlive the parse).
void addDialectOption(CLI::App& cmd, WriteDialect& dialect);
// Adds --fps to `cmd`, filling `fps` (which must outlive the parse).
void addFpsOption(CLI::App& cmd, std::optional<double>& fps);
// readFap(path), resampled to `fps` when given (resampleClip).
Clip readClipAt(const std::string& path, const std::optional<double>& fps);

}  // namespace facemote::cli
