#include "core_cpu/corpus.h"

#include <algorithm>
#include <filesystem>

#include "core_cpu/error.h"
#include "core_cpu/sweep_plan.h"

namespace facemote {
namespace {

namespace fs = std::filesystem;

// Whether `dir` is the directory `exclude` names (which may not exist yet), or holds a run of
// its own (run.json): outputs are never read back as clips.
bool isExcluded(const fs::path& dir, const std::string& exclude) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(dir / "run.json", ec))) return true;
  return !exclude.empty() && fs::equivalent(dir, exclude, ec) && !ec;
}

// The .fap files below `root`, relative to it, sorted.
std::vector<fs::path> filesBelow(const std::string& root, const std::string& exclude,
                                 std::size_t room) {
  std::vector<fs::path> found;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::none, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::directory_entry& entry = *it;
    std::error_code typeEc;
    if (entry.is_directory(typeEc) && !entry.is_symlink(typeEc)) {
      if (it.depth() + 1 > static_cast<int>(kMaxCorpusDepth)) {
        throw InputError(entry.path().string(), 0,
                         "is nested deeper than " + std::to_string(kMaxCorpusDepth) +
                             " directories below " + root);
      }
      if (isExcluded(entry.path(), exclude)) it.disable_recursion_pending();
      continue;
    }
    if (entry.path().extension() != ".fap" || !entry.is_regular_file(typeEc)) continue;
    if (found.size() >= room) {
      throw InputError(root, 0,
                       "holds more than " + std::to_string(kMaxCorpusClips) + " clips in all");
    }
    found.push_back(entry.path().lexically_relative(root));
  }
  if (ec) throw InputError(root, 0, "cannot list the directory: " + ec.message());
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

std::vector<CorpusClip> expandCorpus(std::span<const std::string> arguments,
                                     const std::string& exclude) {
  std::vector<CorpusClip> clips;
  for (const std::string& argument : arguments) {
    std::error_code ec;
    const fs::file_status status = fs::status(argument, ec);
    if (ec) throw InputError(argument, 0, ec.message());
    if (!fs::is_directory(status)) {
      clips.push_back({argument, fs::path(argument).stem().string()});
      continue;
    }
    const std::vector<fs::path> files =
        filesBelow(argument, exclude, kMaxCorpusClips - std::min(clips.size(), kMaxCorpusClips));
    if (files.empty()) throw InputError(argument, 0, "contains no .fap files at any depth");
    for (const fs::path& file : files) {
      fs::path name = file;
      name.replace_extension();
      clips.push_back({(fs::path(argument) / file).string(), name.generic_string()});
    }
  }
  std::vector<std::string> paths;
  for (const CorpusClip& clip : clips) paths.push_back(clip.path);
  requireDistinctFiles(paths);
  return clips;
}

}  // namespace facemote
