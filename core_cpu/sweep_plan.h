#pragma once
// What `facemote sweep` runs and where each output goes: the value lists of the four Effort
// parameters, their cartesian product, the clips, and the names of the outputs (docs/sweep.md).
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core_cpu/effort.h"

namespace facemote {

// The most values one list may expand to, and the most jobs one sweep may hold (20 bytes each).
inline constexpr std::size_t kMaxListValues = 100'000;
inline constexpr std::size_t kMaxSweepJobs = 100'000'000;

// The option names of the four parameters, in Effort order: "--space", "--weight", ...
inline constexpr std::array<std::string_view, 4> kSweepOptions{"--space", "--weight", "--time",
                                                               "--flow"};

// Parses `a,b,c` or `start:stop:count` (inclusive, evenly spaced, count >= 1, count 1 = start).
// Every value must be a finite number in [-1, 1] and appear once. Throws InputError naming
// `option` and the offending text.
std::vector<float> parseValueList(std::string_view text, std::string_view option);

// The values of each parameter, in Effort order; a parameter not swept holds {0}.
using SweepAxes = std::array<std::vector<float>, 4>;

// Every combination, space varying slowest and flow fastest. Throws InputError when it would hold
// more than kMaxSweepJobs sets.
std::vector<Effort> cartesianProduct(const SweepAxes& axes);

// The parameter lists as given (`--space LIST` ..., in Effort order; absent: not swept) and the
// presets (`--preset NAME`): the product of the lists, then each preset; presets alone give just
// the presets, nothing at all the one neutral set. Throws InputError for a bad list or a repeat.
std::vector<Effort> parameterSets(const std::array<std::optional<std::string>, 4>& lists,
                                  const std::vector<std::string>& presets);

// Appends `effort` to `sets` unless it is already there, then throws InputError naming `what`
// (two equal sets would write the same file twice).
void appendDistinct(std::vector<Effort>& sets, const Effort& effort, const std::string& what);

// File names of parameter sets: "s+0.50_w+1.00_t+0.00_f-0.25". Each parameter uses the fewest
// decimals (2 to 6) that keep its distinct values apart across `sets`, so distinct sets get
// distinct names and a sweep's names are the same on every run.
class ParameterNamer {
 public:
  // Throws InputError when two values of a parameter differ by less than 1e-6.
  explicit ParameterNamer(std::span<const Effort> sets);
  std::string name(const Effort& effort) const;

 private:
  std::array<int, 4> decimals_{};
};

// Clip arguments as files to read: a file stays as given; a directory becomes its regular files
// ending in ".fap" (not recursive), sorted by name. Throws InputError for a missing path, a
// directory without .fap files, or a file reached twice; `offerRecursive` (commands that have
// --recursive) makes the error for a directory of subdirectories suggest it.
std::vector<std::string> expandClipArguments(std::span<const std::string> arguments,
                                             bool offerRecursive = false);

// Throws InputError when two of `files` are one file (by their real paths): it would be swept
// twice into one output directory.
void requireDistinctFiles(std::span<const std::string> files);

// One directory name per clip: its file stem, or "stem~N" (N = 1, 2, ...) for every clip that
// shares a stem with another, skipping names already taken. Stems that are not usable names
// ("", ".", "..", or one of the run's own files in DIR: isReservedName) become "clip" and are
// disambiguated the same way.
std::vector<std::string> clipDirectoryNames(std::span<const std::string> paths);
// The same over the names wanted ("beg", or "actors/a/beg" for a nested corpus).
std::vector<std::string> uniqueClipNames(std::vector<std::string> wanted);
// Whether `name`'s first component is one of the files a run keeps in DIR (manifest.jsonl,
// manifest.K-of-N.jsonl, run.json, complete.json, skipped.txt).
bool isReservedName(std::string_view name);

}  // namespace facemote
