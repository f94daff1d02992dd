#include "core_cpu/dataset_finish.h"

#include <xxhash.h>

#include <optional>
#include <span>
#include <unordered_set>
#include <vector>

#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/manifest_reader.h"
#include "core_cpu/resume.h"
#include "core_cpu/run_identity.h"

namespace facemote {
namespace {

// The manifests that list the run's jobs: manifest.jsonl when it exists (an unsharded run, or
// a finish that merged already), else one per shard, all N of which must exist.
std::vector<std::string> manifestSources(const Directory& root, std::size_t shards) {
  if (existsAt(root, kManifestFile)) return {std::string(kManifestFile)};
  if (shards == 1) throw InputError(root.path(), 0, "holds no manifest: no job has finished");
  std::vector<std::string> sources;
  for (std::size_t k = 0; k < shards; ++k) {
    sources.push_back(manifestName({k, shards}));
    if (!existsAt(root, sources.back())) {
      throw InputError(root.pathOf(sources.back()), 0,
                       "missing: shard " + std::to_string(k) + " of " + std::to_string(shards) +
                           " has not started");
    }
  }
  return sources;
}

// Every job once, every output once (by a 64-bit hash of its name) and with its content hash.
class ListingCheck {
 public:
  explicit ListingCheck(std::size_t jobs) : seen_(jobs, false) {}
  void add(const ManifestRecord& record, const Directory& root, const std::string& path) {
    const int line = static_cast<int>(record.number);
    if (seen_[record.job]) {
      throw InputError(path, line, "job " + std::to_string(record.job) + " is listed twice");
    }
    if (!outputs_.insert(XXH3_64bits(record.output.data(), record.output.size())).second) {
      throw InputError(path, line, record.output + " is listed twice");
    }
    if (!outputMatches(root, record.output, record.hash)) {
      throw InputError(
          path, line,
          root.pathOf(record.output) + " is missing or does not hold its hash " + record.hash);
    }
    seen_[record.job] = true;
    ++count_;
  }
  // Throws naming the first job no manifest lists.
  void requireAll(const Directory& root) const {
    if (count_ == seen_.size()) return;
    std::size_t first = 0;
    while (seen_[first]) ++first;
    throw InputError(root.path(), 0,
                     "incomplete: " + std::to_string(seen_.size() - count_) + " of " +
                         std::to_string(seen_.size()) + " jobs are not listed (the first is job " +
                         std::to_string(first) + "); run or resume the shards that hold them");
  }

 private:
  std::vector<bool> seen_;
  std::unordered_set<std::uint64_t> outputs_;
  std::size_t count_ = 0;
};

// Writes manifest.jsonl from the shards' manifests, in shard order, atomically.
void mergeManifests(const Directory& root, std::span<const std::string> sources, std::size_t jobs) {
  ReplacementFile merged(root, std::string(kManifestFile));
  for (const std::string& source : sources) {
    ManifestReader reader(root, source);
    ManifestRecord record;
    while (reader.next(record, jobs)) merged.add(record.line);
  }
  merged.commit();
}

}  // namespace

FinishResult finishDataset(const std::string& dir) {
  const Directory root = Directory::open(dir);
  const std::optional<RunIdentity> identity = readRunIdentity(root);
  if (!identity) {
    throw InputError(dir, 0, "holds no run.json: not the directory of a sweep");
  }
  const std::size_t jobs = runJobs(*identity, root.pathOf(kRunFile));
  const std::size_t shards = shardCountIn(root).value_or(1);
  const std::vector<std::string> sources = manifestSources(root, shards);
  ListingCheck check(jobs);
  for (const std::string& source : sources) {
    ManifestReader reader(root, source);
    ManifestRecord record;
    while (reader.next(record, jobs)) check.add(record, root, reader.path());
  }
  check.requireAll(root);
  // Every shard has finished, so what a killed writer left of the run's own files can go.
  std::vector<std::string> own{std::string(kManifestFile), std::string(kRunFile),
                               std::string(kCompleteFile), std::string(kSkippedFile)};
  for (std::size_t k = 0; k < shards; ++k) own.push_back(manifestName({k, shards}));
  removeTemporariesOf(root, own);
  const bool merge = sources.size() > 1 || sources.front() != kManifestFile;
  if (merge) mergeManifests(root, sources, jobs);
  markComplete(root, jobs);
  for (std::size_t k = 0; merge && k < shards; ++k) {
    removeFileAt(root, manifestName({k, shards}));
  }
  root.sync();
  return {jobs, shards};
}

}  // namespace facemote
