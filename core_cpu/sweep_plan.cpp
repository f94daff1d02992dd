#include "core_cpu/sweep_plan.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core_cpu/error.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

// `s` without leading and trailing spaces and tabs.
std::string_view trimBlanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? at : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

std::size_t parseStepCount(std::string_view item, std::string_view text, std::string_view option) {
  const std::string_view digits = trimBlanks(item);
  std::size_t count = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), count);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || count < 1 ||
      count > kMaxListValues) {
    throw InputError(std::string(option) + ": the count in " + singleQuoted(text) +
                     " must be an integer from 1 to " + std::to_string(kMaxListValues));
  }
  return count;
}

// start:stop:count, both ends included; the last value is `stop` exactly.
std::vector<float> parseStartStopCount(std::string_view text, std::string_view option) {
  const std::vector<std::string_view> parts = split(text, ':');
  if (parts.size() != 3) {
    throw InputError(std::string(option) + ": expected a,b,c or start:stop:count, got " +
                     singleQuoted(text));
  }
  const double start = parseEffortValue(parts[0], option);
  const double stop = parseEffortValue(parts[1], option);
  const std::size_t count = parseStepCount(parts[2], text, option);
  std::vector<float> values;
  for (std::size_t i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    values.push_back(
        static_cast<float>(i + 1 == count && count > 1 ? stop : start + (stop - start) * t));
  }
  return values;
}

std::string formatFixed(float value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.*f", decimals, static_cast<double>(value + 0.0f));
  return text;
}

float component(const Effort& e, std::size_t p) {
  const std::array<float, 4> v{e.space, e.weight, e.time, e.flow};
  return v[p];
}

// Why a directory gave no clips; a user who keeps clips in subfolders is told they are not read.
std::string noFapFilesText(std::size_t subdirectories, bool offerRecursive) {
  if (subdirectories == 0) return "contains no .fap files";
  return "contains no .fap files, only " +
         countText(subdirectories, "subdirectory", "subdirectories") +
         ": directories are not searched recursively; give the subdirectories themselves (DIR/*/)" +
         (offerRecursive ? ", or --recursive" : "");
}

}  // namespace

std::vector<float> parseValueList(std::string_view text, std::string_view option) {
  std::vector<float> values;
  if (text.find(':') != std::string_view::npos) {
    values = parseStartStopCount(text, option);
  } else {
    for (std::string_view item : split(text, ','))
      values.push_back(static_cast<float>(parseEffortValue(item, option)));
  }
  if (values.size() > kMaxListValues) {
    throw InputError(std::string(option) + ": more than " + std::to_string(kMaxListValues) +
                     " values");
  }
  std::set<float> seen;
  for (float v : values) {
    if (!seen.insert(v + 0.0f).second) {
      throw InputError(std::string(option) + ": " + numberText(v) + " appears twice in " +
                       singleQuoted(text) + "; each value is swept once");
    }
  }
  return values;
}

std::vector<Effort> cartesianProduct(const SweepAxes& axes) {
  std::size_t total = 1;
  for (const auto& axis : axes) {
    total *= axis.size();
    if (total > kMaxSweepJobs) {
      throw InputError("the parameter lists make more than " + std::to_string(kMaxSweepJobs) +
                       " parameter sets");
    }
  }
  std::vector<Effort> sets;
  sets.reserve(total);
  for (float s : axes[0])
    for (float w : axes[1])
      for (float t : axes[2])
        for (float f : axes[3]) sets.push_back(Effort{s, w, t, f});
  return sets;
}

void appendDistinct(std::vector<Effort>& sets, const Effort& effort, const std::string& what) {
  const auto same = [&](const Effort& e) {
    for (std::size_t p = 0; p < 4; ++p)
      if (component(e, p) != component(effort, p)) return false;
    return true;
  };
  if (std::any_of(sets.begin(), sets.end(), same)) {
    throw InputError(what + " repeats a parameter set already in the sweep");
  }
  sets.push_back(effort);
}

std::vector<Effort> parameterSets(const std::array<std::optional<std::string>, 4>& lists,
                                  const std::vector<std::string>& presets) {
  SweepAxes axes;
  bool anyList = false;
  for (std::size_t p = 0; p < 4; ++p) {
    axes[p] = lists[p] ? parseValueList(*lists[p], kSweepOptions[p]) : std::vector<float>{0.0f};
    anyList = anyList || lists[p].has_value();
  }
  std::vector<Effort> sets;
  if (anyList || presets.empty()) sets = cartesianProduct(axes);
  for (const std::string& name : presets)
    appendDistinct(sets, presetByName(name), "--preset " + name);
  return sets;
}

ParameterNamer::ParameterNamer(std::span<const Effort> sets) {
  for (std::size_t p = 0; p < 4; ++p) {
    std::set<float> values;
    for (const Effort& e : sets) values.insert(component(e, p) + 0.0f);
    const std::vector<float> sorted(values.begin(), values.end());
    int d = 2;
    const auto apart = [&](int decimals) {
      for (std::size_t i = 1; i < sorted.size(); ++i)
        if (formatFixed(sorted[i - 1], decimals) == formatFixed(sorted[i], decimals)) return false;
      return true;
    };
    while (d <= 6 && !apart(d)) ++d;
    if (d > 6) {
      throw InputError(std::string(kSweepOptions[p]) +
                       ": two values differ by less than 1e-6; their outputs would share a name");
    }
    decimals_[p] = d;
  }
}

std::string ParameterNamer::name(const Effort& effort) const {
  static constexpr char kLetters[] = "swtf";
  std::string name;
  for (std::size_t p = 0; p < 4; ++p) {
    if (p > 0) name += '_';
    name += kLetters[p] + formatFixed(component(effort, p), decimals_[p]);
  }
  return name;
}

std::vector<std::string> expandClipArguments(std::span<const std::string> arguments,
                                             bool offerRecursive) {
  std::vector<std::string> files;
  for (const std::string& argument : arguments) {
    std::error_code ec;
    const fs::file_status status = fs::status(argument, ec);
    if (ec) throw InputError(argument, 0, ec.message());
    if (!fs::is_directory(status)) {
      files.push_back(argument);
      continue;
    }
    std::vector<std::string> names;
    std::size_t subdirectories = 0;
    for (const fs::directory_entry& entry : fs::directory_iterator(argument, ec)) {
      const fs::path name = entry.path().filename();
      if (name.extension() == ".fap" && entry.is_regular_file(ec)) names.push_back(name.string());
      if (entry.is_directory(ec)) ++subdirectories;
    }
    if (ec) throw InputError(argument, 0, "cannot list the directory: " + ec.message());
    if (names.empty())
      throw InputError(argument, 0, noFapFilesText(subdirectories, offerRecursive));
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) files.push_back((fs::path(argument) / name).string());
  }
  requireDistinctFiles(files);
  return files;
}

void requireDistinctFiles(std::span<const std::string> files) {
  std::map<fs::path, std::string> seen;
  for (const std::string& file : files) {
    std::error_code ec;
    const fs::path key = fs::weakly_canonical(file, ec);
    const auto [it, fresh] = seen.emplace(ec ? fs::path(file) : key, file);
    if (!fresh) throw InputError(file, 0, "is the same file as " + it->second + "; give it once");
  }
}

bool isReservedName(std::string_view name) {
  const std::string_view top = name.substr(0, name.find('/'));
  return top == "manifest.jsonl" || top == "run.json" || top == "complete.json" ||
         top == "skipped.txt" || (top.starts_with("manifest.") && top.ends_with(".jsonl"));
}

std::vector<std::string> clipDirectoryNames(std::span<const std::string> paths) {
  std::vector<std::string> stems;
  for (const std::string& path : paths) stems.push_back(fs::path(path).stem().string());
  return uniqueClipNames(stems);
}

std::vector<std::string> uniqueClipNames(std::vector<std::string> stems) {
  std::map<std::string, int> uses;
  for (std::string& stem : stems) {
    if (stem.empty() || stem == "." || stem == ".." || isReservedName(stem)) stem = "clip";
    ++uses[stem];
  }
  std::set<std::string> taken;
  for (const auto& [stem, count] : uses)
    if (count == 1) taken.insert(stem);
  std::vector<std::string> names;
  for (const std::string& stem : stems) {
    if (uses[stem] == 1) {
      names.push_back(stem);
      continue;
    }
    int n = 1;
    while (taken.count(stem + "~" + std::to_string(n)) != 0) ++n;
    names.push_back(stem + "~" + std::to_string(n));
    taken.insert(names.back());
  }
  return names;
}

}  // namespace facemote
