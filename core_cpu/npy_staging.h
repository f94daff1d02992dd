#pragma once
// The staging directory of a NumPy dataset being made (docs/datasets.md, "Resume and shards"):
// DIR/.dataset-staging holds run.json, the dataset.json to be, every array at its full size and
// one journal per shard (manifest.jsonl, or manifest.K-of-N.jsonl), each line a job whose rows
// of outputs.npy are written and synced, with their hash. Finishing checks every job and moves
// the arrays, then dataset.json, into DIR.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core_cpu/directory.h"
#include "core_cpu/npy_shared.h"

namespace facemote {

inline constexpr std::string_view kStagingDir = ".dataset-staging";
// In DIR once the dataset is complete, written last; in the staging directory meanwhile.
inline constexpr std::string_view kDatasetFile = "dataset.json";
inline constexpr std::string_view kOutputsArray = "outputs.npy";
inline constexpr std::string_view kJobOffsetsArray = "job_offsets.npy";
// The largest dataset.json read back.
inline constexpr std::size_t kMaxDatasetFile = 256u << 20;

// The journal line of job `job` whose rows of outputs.npy hash to `hash` (contentHash of their
// bytes): {"job":J,"output":"outputs.npy","hash":"xxh3-128:..."} and a newline.
std::string npyJournalLine(std::size_t job, const std::string& hash);

// An order-free digest of (job, hash) pairs: what an unsharded run vouches for (the jobs it
// wrote, hashing the very bytes it wrote and synced, and the jobs its resume read back and
// checked), so that its finish can tell its journal lists exactly those hashes without reading
// outputs.npy again (finishDataset, core_cpu/dataset_finish.h). 16 bytes whatever the jobs.
class JobHashTally {
 public:
  void add(std::size_t job, std::string_view hash);
  bool operator==(const JobHashTally&) const = default;

 private:
  std::uint64_t count_ = 0;
  std::uint64_t sum_ = 0;  // of a 64-bit hash of each pair, modulo 2^64
};

// Whether rows [first, first + rows) of `outputs` (a 2-D array) hash to `hash`.
bool rowsHold(const SharedNpyFile& outputs, std::uint64_t first, std::uint64_t rows,
              const std::string& hash);

// Puts the staged dataset in place: each array named in the staged dataset.json is synced and
// hard-linked over its name in DIR (the staging keeps its own link, so a publish that is killed
// can be run again), then DIR/dataset.json is written from the staged one, then the staging
// directory is removed. Throws InputError for a staged dataset.json that is not this layout's,
// IoError for an I/O failure.
void publishStaging(const Directory& root);

// Removes DIR/.dataset-staging and every file in it (what a killed publish left beside a
// complete dataset). Nothing when there is none. Throws IoError.
void removeStaging(const Directory& root);

}  // namespace facemote
