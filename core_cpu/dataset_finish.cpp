#include "core_cpu/dataset_finish.h"

#include <xxhash.h>

#include <functional>
#include <optional>
#include <span>
#include <unordered_set>
#include <vector>

#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/json_file.h"
#include "core_cpu/manifest_reader.h"
#include "core_cpu/npy_staging.h"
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

// Whether the record's output holds its hash; "" when it does, else what is wrong.
using HoldsCheck = std::function<std::string(const ManifestRecord& record)>;

// Every job once, every output once (by a 64-bit hash of its name; unless the outputs are slices
// of one array) and with its content hash.
class ListingCheck {
 public:
  ListingCheck(std::size_t jobs, HoldsCheck holds, bool filePerJob)
      : seen_(jobs, false), holds_(std::move(holds)), filePerJob_(filePerJob) {}
  void add(const ManifestRecord& record, const std::string& path) {
    const int line = static_cast<int>(record.number);
    if (seen_[record.job]) {
      throw InputError(path, line, "job " + std::to_string(record.job) + " is listed twice");
    }
    if (filePerJob_ &&
        !outputs_.insert(XXH3_64bits(record.output.data(), record.output.size())).second) {
      throw InputError(path, line, record.output + " is listed twice");
    }
    if (const std::string wrong = holds_(record); !wrong.empty()) {
      throw InputError(path, line, wrong);
    }
    seen_[record.job] = true;
    ++count_;
  }
  // Adds every line of the manifests `sources` in `dir`, then requires every job listed.
  void addAll(const Directory& dir, std::span<const std::string> sources) {
    for (const std::string& source : sources) {
      ManifestReader reader(dir, source);
      ManifestRecord record;
      while (reader.next(record, seen_.size())) add(record, reader.path());
    }
    requireAll(dir);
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
  HoldsCheck holds_;
  bool filePerJob_;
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

// Whether the journals `sources` of the staging directory list every job of the run once, each
// of outputs.npy, with exactly the (job, hash) pairs of `vouched`. Throws as checkStagedJobs for
// a job listed twice or missing.
bool listsVouched(const Directory& staging, std::span<const std::string> sources, std::size_t jobs,
                  const JobHashTally& vouched) {
  JobHashTally listed;
  bool outputsOnly = true;
  ListingCheck check(
      jobs,
      [&](const ManifestRecord& record) -> std::string {
        outputsOnly = outputsOnly && record.output == kOutputsArray;
        listed.add(record.job, record.hash);
        return "";
      },
      false);
  check.addAll(staging, sources);
  return outputsOnly && listed == vouched;
}

// Checks the journals listed in `sources` of the staging directory: every job of the run once,
// its rows of outputs.npy (job_offsets.npy says which) holding its hash; with `vouched`, the rows
// of a journal that lists exactly those pairs are not read again.
void checkStagedJobs(const Directory& staging, std::span<const std::string> sources,
                     std::size_t jobs, const JobHashTally* vouched) {
  if (vouched != nullptr && listsVouched(staging, sources, jobs, *vouched)) return;
  const SharedNpyFile outputs = SharedNpyFile::openExisting(staging, std::string(kOutputsArray));
  const SharedNpyFile offsets = SharedNpyFile::openExisting(staging, std::string(kJobOffsetsArray));
  if (offsets.dtype() != NpyDtype::kInt64 || offsets.elementCount() != jobs + 1) {
    throw InputError(offsets.path(), 0, "expected " + std::to_string(jobs + 1) + " <i8 offsets");
  }
  ListingCheck check(
      jobs,
      [&](const ManifestRecord& record) -> std::string {
        std::int64_t rows[2] = {0, 0};
        offsets.readBytes(record.job, 2, reinterpret_cast<char*>(rows));
        if (record.output == kOutputsArray && rows[0] >= 0 && rows[1] >= rows[0] &&
            rowsHold(outputs, static_cast<std::uint64_t>(rows[0]),
                     static_cast<std::uint64_t>(rows[1] - rows[0]), record.hash)) {
          return "";
        }
        return "job " + std::to_string(record.job) + ": its rows of " + outputs.path() +
               " do not hold its hash " + record.hash;
      },
      false);
  check.addAll(staging, sources);
}

// A NumPy dataset's finish: the staged jobs checked, then the dataset put in place. A complete
// dataset (dataset.json, no staging) is finished already.
FinishResult finishNpyDataset(const Directory& root, const JobHashTally* vouched) {
  if (existsAt(root, kDatasetFile)) {  // written last: every array is in place
    const std::string path = root.pathOf(kDatasetFile);
    const nlohmann::json dataset =
        parseJson(*readFileAt(root, kDatasetFile, kMaxDatasetFile), path);
    removeStaging(root);  // what a finish killed after dataset.json left
    return {runJobs(RunIdentity::parse(dataset.dump()), path), 1};
  }
  const Directory staging = root.sub(kStagingDir, false);
  const std::optional<RunIdentity> identity = readRunIdentity(staging);
  if (!identity) throw InputError(staging.path(), 0, "holds no run.json: no shard has started");
  const std::size_t jobs = runJobs(*identity, staging.pathOf(kRunFile));
  const std::size_t shards = shardCountIn(staging).value_or(1);
  checkStagedJobs(staging, manifestSources(staging, shards), jobs, shards == 1 ? vouched : nullptr);
  publishStaging(root);
  return {jobs, shards};
}

}  // namespace

FinishResult finishDataset(const std::string& dir, const JobHashTally* vouched) {
  const Directory root = Directory::open(dir);
  if (existsAt(root, kStagingDir) || (existsAt(root, kDatasetFile) && !existsAt(root, kRunFile))) {
    return finishNpyDataset(root, vouched);
  }
  const std::optional<RunIdentity> identity = readRunIdentity(root);
  if (!identity) {
    throw InputError(dir, 0, "holds no run.json: not the directory of a sweep");
  }
  const std::size_t jobs = runJobs(*identity, root.pathOf(kRunFile));
  const std::size_t shards = shardCountIn(root).value_or(1);
  const std::vector<std::string> sources = manifestSources(root, shards);
  ListingCheck check(
      jobs,
      [&](const ManifestRecord& record) -> std::string {
        if (outputMatches(root, record.output, record.hash)) return "";
        return root.pathOf(record.output) + " is missing or does not hold its hash " + record.hash;
      },
      true);
  check.addAll(root, sources);
  // Every shard has finished, so what a killed writer left of the run's own files can go.
  std::vector<std::string> own{std::string(kManifestFile), std::string(kRunFile),
                               std::string(kCompleteFile), std::string(kSkippedFile),
                               std::string(kProvenanceFile)};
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
