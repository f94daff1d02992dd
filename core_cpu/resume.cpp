#include "core_cpu/resume.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <memory>
#include <optional>
#include <unordered_set>

#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/manifest_reader.h"

namespace facemote {
namespace {

void checkRecord(const ManifestRecord& record, const JobCatalog& catalog, const ResumeState& state,
                 const std::string& path) {
  const int line = static_cast<int>(record.number);
  if (!catalog.mine.contains(record.job)) {
    throw InputError(path, line,
                     "job " + std::to_string(record.job) + " is not one of this shard's jobs (" +
                         std::to_string(catalog.mine.begin) + " to " +
                         std::to_string(catalog.mine.end) + ")");
  }
  if (state.done[record.job]) {
    throw InputError(path, line, "job " + std::to_string(record.job) + " is listed twice");
  }
  if (record.line != catalog.line(record.job, record.hash)) {
    throw InputError(path, line,
                     "is not the line this run writes for job " + std::to_string(record.job) +
                         " (expected output " + catalog.output(record.job) +
                         "); the directory holds another run");
  }
}

// Whether `name` is one of `names` (when `outputs`), or a temporary of one.
bool isLeftover(const std::string& name, const std::unordered_set<std::string>& names,
                bool outputs) {
  if (outputs && names.count(name) != 0) return true;
  const std::size_t tmp = name.rfind(".tmp-");
  return name.size() > 1 && name[0] == '.' && tmp != std::string::npos && tmp > 1 &&
         names.count(name.substr(1, tmp - 1)) != 0;
}

// Removes the leftovers of `names` in the directory `relative` below root (the files themselves
// too when `outputs`); returns how many.
std::size_t removeLeftovers(const Directory& root, const std::string& relative,
                            const std::unordered_set<std::string>& names, bool outputs) {
  std::optional<Directory> dir;
  try {
    dir.emplace(root.sub(relative, false));
  } catch (const IoError& e) {
    if (e.err() == ENOENT) return 0;  // the run never reached this directory
    throw;
  }
  std::vector<std::string> leftovers;  // listed first: removing while listing may skip names
  forEachName(*dir, [&](const std::string& name) {
    struct stat st {};
    if (isLeftover(name, names, outputs) &&
        ::fstatat(dir->fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode)) {
      leftovers.push_back(name);
    }
  });
  std::size_t removed = 0;
  for (const std::string& name : leftovers) removed += removeFileAt(*dir, name) ? 1 : 0;
  if (removed > 0) dir->sync();
  return removed;
}

// Removes this shard's unfinished outputs and their temporaries, one directory at a time (the
// names of one directory's unfinished outputs are held at once, not the whole run's).
std::size_t cleanUnfinished(const Directory& root, const JobCatalog& catalog,
                            const ResumeState& state) {
  std::size_t removed = 0;
  std::string current;
  std::unordered_set<std::string> names;
  for (std::size_t job = catalog.mine.begin; job < catalog.mine.end; ++job) {
    if (state.done[job]) continue;
    const std::filesystem::path output = catalog.output(job);
    const std::string parent = output.parent_path().string();
    if (parent != current && !names.empty()) {
      removed += removeLeftovers(root, current, names, true);
      names.clear();
    }
    current = parent;
    names.insert(output.filename().string());
  }
  if (!names.empty()) removed += removeLeftovers(root, current, names, true);
  return removed;
}

}  // namespace

std::size_t removeTemporariesOf(const Directory& dir, std::span<const std::string> names) {
  std::unordered_set<std::string> temporariesOf;
  for (const std::string& name : names) temporariesOf.insert(name);
  return removeLeftovers(dir, "", temporariesOf, false);
}

ResumeState resumeRun(const Directory& root, const std::string& name, const JobCatalog& catalog) {
  ResumeState state;
  state.removed = removeTemporariesOf(root, std::span(&name, 1));
  state.done.assign(catalog.jobs, false);
  if (existsAt(root, name)) {
    ManifestReader reader(root, name);
    ReplacementFile rewrite(root, name);
    ManifestRecord record;
    while (reader.next(record, catalog.jobs)) {
      checkRecord(record, catalog, state, reader.path());
      const bool holds = catalog.holds ? catalog.holds(record.job, record.hash)
                                       : outputMatches(root, record.output, record.hash);
      if (!holds) {
        ++state.redone;
        continue;
      }
      state.done[record.job] = true;
      ++state.kept;
      rewrite.add(record.line);
    }
    state.droppedTail = reader.droppedTail();
    rewrite.commit();
  }
  if (!catalog.holds) state.removed += cleanUnfinished(root, catalog, state);
  return state;
}

}  // namespace facemote
