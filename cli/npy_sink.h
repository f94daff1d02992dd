#pragma once
// The NumPy format of `sweep` and `augment` (`--format npy`, docs/datasets.md, "NumPy datasets"):
// one directory of .npy arrays that numpy.load reads with no facemote code, and dataset.json.
// Laid out from the plan in DIR/.dataset-staging (core_cpu/npy_staging.h) by whichever process
// needs them first, shards and resumed runs alike; each job's rows are written in place as it
// finishes (in any order) and listed, with their hash, in this shard's journal once synced. The
// dataset lands in DIR when every job is listed (finishDataset), dataset.json last.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "cli/job_runner.h"
#include "core_cpu/append_file.h"
#include "core_cpu/content_hash.h"
#include "core_cpu/dataset_layout.h"
#include "core_cpu/directory.h"
#include "core_cpu/npy_shared.h"
#include "core_cpu/npy_staging.h"

namespace facemote::cli {

// The version of the layout and of dataset.json's keys; a change that breaks a reader bumps it.
inline constexpr int kDatasetSchemaVersion = 1;

// Refuses, before anything is written, a DIR that holds any of `inputs`, or where one of the
// dataset's files is something other than a regular file (a link, a directory), or its staging
// directory something other than a directory. Throws InputError. Whether DIR may hold a dataset
// or a staged run already is runNpy's (cli/npy_run.h).
void checkNpyOutputs(const std::string& dir, std::span<const std::string> inputs);

// dataset.json as the finished dataset holds it: the schema, `description` (provenance, design),
// the clips, the columns and every array's dtype and shape. The same bytes from every shard.
std::string npyDatasetJson(const JobPlan& plan, const nlohmann::ordered_json& description);

// Every array of the dataset in the staging directory, opened, or created (and filled with what
// the plan knows: inputs, masks, parameters, offsets) when absent. The clips' own arrays (inputs,
// masks, FAP 1/2 fields, frames, offsets: W2's 570 MB, written at the disk's pace, 0.3 s) are
// laid out on a thread of their own while the jobs run; nothing reads them before the finish.
class NpyStaging {
 public:
  // Throws InputError (another layout there, a link), IoError (a full disk, an I/O failure) for
  // the arrays of the jobs; waitForClipArrays for the clips'. `staging` and `plan` must outlive
  // the clips' layout (the destructor waits for it).
  NpyStaging(const Directory& staging, const JobPlan& plan);
  // Waits until the clips' arrays are in place; rethrows what stopped their layout.
  void waitForClipArrays();

  // Writes job `job`'s affected values (`values`, its rows of outputs.npy) in place, through
  // one DirectStream: from one thread at a time, in job order where it can (a gap costs two
  // partial blocks through the page cache); in the file by the next sync() at the latest. In
  // pieces of kPieceValues, each handed to `written` (if any) once copied.
  void writeJob(std::size_t job, std::span<const float> values,
                const std::function<void(std::span<const float>)>& written = {});
  // Whether job `job`'s rows of outputs.npy hash to `hash` (rows written since the last sync()
  // may not be in the file yet).
  bool holds(std::size_t job, const std::string& hash) const;
  // Makes the rows written so far durable.
  void sync() {
    rows_.flush();
    arrays_.front().sync();
  }
  // Starts writing to disk the rows written so far that went through the page cache, after
  // waiting for what the last call started and dropping it (SharedNpyFile::startWriteback);
  // nothing while the rows go through O_DIRECT (their few partial blocks wait for sync()).
  void startWriteback() const {
    if (!rows_.direct()) arrays_.front().startWriteback();
  }

 private:
  // A job's rows go to the stream 64 KiB at a time, so that `written` reads each from cache.
  static constexpr std::size_t kPieceValues = 16384;
  std::vector<std::uint64_t> jobRows_;  // job j's rows in outputs.npy: [jobRows_[j], [j + 1])
  std::vector<SharedNpyFile> arrays_;   // the jobs' arrays, outputs.npy first
  DirectStream rows_;                   // outputs.npy's
  std::vector<SharedNpyFile> clipArrays_;
  std::exception_ptr clipFailure_;
  std::jthread clipLayout_;  // last: joined before the members it writes go
};

// Writes on a thread of its own: the backend's thread makes each output's rows (OutputRows, as
// it gathers the affected values: one pass) and queues them (at most kMaxQueuedBytes, or one
// job; as much again of written buffers is kept for reuse), and the writer writes them in place,
// hashes them and keeps the journal, so on the CPU backend the kernel and the writing run on two
// cores. A value that is not finite is refused as its job is handed over.
class NpyDatasetSink final : public OutputSink {
 public:
  // Appends to the journal `journal` in `staging` (created, or opened when it exists and
  // `append`: a resumed run's), adding each (job, hash) it lists to `listed`. `expected`: the
  // jobs this invocation runs. `arrays`, `plan`, `rows` and `listed` must outlive the sink.
  NpyDatasetSink(NpyStaging& arrays, const Directory& staging, const JobPlan& plan,
                 const OutputRows& rows, const std::string& journal, bool append,
                 std::size_t expected, JobHashTally& listed);
  ~NpyDatasetSink() override;

  // Queues the job; rethrows a failure of the writer.
  void write(std::size_t job, const Clip& out) override;
  // Waits for the writer, lists what is written; throws the writer's failure, or
  // std::logic_error (an internal error) unless every expected job was written. Then waits for
  // the clips' arrays (NpyStaging::waitForClipArrays), rethrowing what stopped them.
  void complete() override;
  // Waits for the writer (the jobs queued are written), lists what is written: a later --resume
  // keeps it.
  void keepFinished() override;
  // After complete() or keepFinished() (the writer counts them).
  std::size_t finished() const override { return finished_; }
  double samples() const override { return samples_; }
  std::string keptWhere() const override;

 private:
  struct Queued {
    std::size_t job;
    std::vector<float> values;  // gathered, then made into its rows
  };
  struct Waiting {
    std::string line;
    std::string hash;
    std::size_t job;
  };
  void writeLoop();
  // Whether the writer, asleep, should wake (under mutex_).
  bool worthWaking() const;
  // Waits until jobs are queued or the sink closes; nothing when closed and drained.
  std::optional<Queued> next();
  void writeRows(Queued& queued);
  // Stops the writer once the queue is drained and joins it.
  void close();
  // Syncs the rows written since the last flush, then lists them in one append.
  void flush();

  static constexpr std::size_t kBatch = 256;
  // Every this many bytes written the writer starts the writeback of the rows that went through
  // the page cache (all of them where O_DIRECT is refused; NpyStaging::startWriteback), waiting
  // only for the last such: a batch of 256 long jobs (W2's 256 jobs of 100,000 frames, 5 GB)
  // otherwise reaches the disk only at the final sync, after the kernel is done.
  static constexpr std::size_t kWritebackBytes = 32u << 20;
  static constexpr std::size_t kMaxQueuedBytes = 32u << 20;
  // The writer sleeps until this many jobs or bytes are queued (or the sink closes): one wake-up,
  // a futex call on each side, for several jobs.
  static constexpr std::size_t kWakeJobs = 8;
  static constexpr std::size_t kWakeBytes = 1u << 20;
  NpyStaging& arrays_;
  const JobPlan& plan_;
  const OutputRows& rows_;
  ContentHasher hasher_;  // the writer's
  AppendFile journal_;
  std::size_t expected_;
  std::vector<Waiting> waiting_;  // written, not yet synced and listed
  std::size_t unsentBytes_ = 0;   // written since the last flush or startWriteback
  std::size_t finished_ = 0;      // jobs listed
  double samples_ = 0;
  JobHashTally& listed_;  // the caller's; the writer adds to it until close()

  std::mutex mutex_;  // guards what follows, shared with the writer
  std::condition_variable changed_;
  std::deque<Queued> queue_;
  std::size_t queuedBytes_ = 0;
  std::vector<std::vector<float>> spare_;  // written buffers, for the next outputs
  std::size_t spareBytes_ = 0;             // their capacity: at most kMaxQueuedBytes
  bool producerWaits_ = false;             // write() waits for room
  bool writerWaits_ = false;               // the writer sleeps until worthWaking()
  bool closing_ = false;
  std::exception_ptr failure_;  // the writer's; it stops at the first
  std::thread writer_;
};

}  // namespace facemote::cli
