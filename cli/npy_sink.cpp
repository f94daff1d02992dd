#include "cli/npy_sink.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <utility>

#include "core_cpu/content_hash.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/dataset_layout.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/npy_staging.h"
#include "core_cpu/output_guard.h"

namespace facemote::cli {
namespace {

namespace fs = std::filesystem;

// Jobs whose parameters, clips and frames are written at once while laying out the arrays.
constexpr std::size_t kJobBlock = 65536;

// One array of the layout: its name, dtype and shape, and what the plan fills it with.
struct ArraySpec {
  const char* name;
  NpyDtype dtype;
  std::vector<std::uint64_t> shape;
  SharedNpyFile::Fill fill;
  bool perClip = false;  // the clips' own arrays, which nothing reads before the finish
};

nlohmann::ordered_json fapColumns(std::span<const int> faps) {
  nlohmann::ordered_json columns = nlohmann::ordered_json::array();
  for (int fap : faps) columns.push_back({{"fap", fap}, {"name", fapInfo(fap).name}});
  return columns;
}

std::vector<int> clipFrames(const JobPlan& plan) {
  std::vector<int> frames;
  for (const Clip& clip : plan.clips) frames.push_back(clip.frames);
  return frames;
}

std::vector<int> jobFrames(const JobPlan& plan, std::size_t first, std::size_t count) {
  std::vector<int> frames;
  for (std::size_t j = first; j < first + count; ++j)
    frames.push_back(plan.clips[plan.jobs[j].clip].frames);
  return frames;
}

// Calls `each(first, count)` over the plan's jobs, a block at a time.
void forJobBlocks(const JobPlan& plan, const std::function<void(std::size_t, std::size_t)>& each) {
  for (std::size_t first = 0; first < plan.jobs.size(); first += kJobBlock) {
    each(first, std::min(kJobBlock, plan.jobs.size() - first));
  }
}

// The per-job arrays' specs: parameters, clip, frames and row offsets of every job.
void addJobArrays(std::vector<ArraySpec>& specs, const JobPlan& plan,
                  const std::vector<std::uint64_t>& jobRows) {
  const std::uint64_t jobs = plan.jobs.size();
  specs.push_back({"params.npy", NpyDtype::kFloat32, {jobs, 4}, [&plan](SharedNpyFile& file) {
                     forJobBlocks(plan, [&](std::size_t first, std::size_t count) {
                       std::vector<float> params;
                       for (std::size_t j = first; j < first + count; ++j) {
                         const Effort& e = plan.jobs[j].effort;
                         params.insert(params.end(), {e.space, e.weight, e.time, e.flow});
                       }
                       file.write<float>(first * 4, params);
                     });
                   }});
  specs.push_back({"job_clip.npy", NpyDtype::kInt32, {jobs}, [&plan](SharedNpyFile& file) {
                     forJobBlocks(plan, [&](std::size_t first, std::size_t count) {
                       std::vector<std::int32_t> clips;
                       for (std::size_t j = first; j < first + count; ++j)
                         clips.push_back(static_cast<std::int32_t>(plan.jobs[j].clip));
                       file.write<std::int32_t>(first, clips);
                     });
                   }});
  specs.push_back({"job_frames.npy", NpyDtype::kInt32, {jobs}, [&plan](SharedNpyFile& file) {
                     forJobBlocks(plan, [&](std::size_t first, std::size_t count) {
                       file.write<std::int32_t>(first, jobFrames(plan, first, count));
                     });
                   }});
  specs.push_back(
      {"job_offsets.npy", NpyDtype::kInt64, {jobs + 1}, [&jobRows](SharedNpyFile& file) {
         const std::vector<std::int64_t> offsets(jobRows.begin(), jobRows.end());
         file.write<std::int64_t>(0, offsets);
       }});
}

// Calls `each(row, clip)` for every input clip, `row` its first row in the per-clip arrays.
void forClipRows(const JobPlan& plan,
                 const std::function<void(std::uint64_t row, const Clip& clip)>& each) {
  const std::vector<std::uint64_t> rows = rowOffsets(clipFrames(plan));
  for (std::size_t c = 0; c < plan.clips.size(); ++c) each(rows[c], plan.clips[c]);
}

// A clip's FAP 1 (`kVisemeFields`, Clip::viseme) or FAP 2 fields, frame by frame.
template <std::size_t kFields, class Fields>
std::vector<float> fieldRows(const Clip& clip, Fields (Clip::*fields)(int) const) {
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(clip.frames) * kFields);
  for (int f = 0; f < clip.frames; ++f) {
    const Fields frame = (clip.*fields)(f);
    values.insert(values.end(), frame.begin(), frame.end());
  }
  return values;
}

// The per-clip arrays' specs: each input clip once (values, masks, FAP 1/2 fields), its frames
// and row offsets.
void addClipArrays(std::vector<ArraySpec>& specs, const JobPlan& plan) {
  const std::uint64_t clips = plan.clips.size();
  const std::uint64_t rows = rowOffsets(clipFrames(plan)).back();
  specs.push_back(
      {"inputs.npy", NpyDtype::kFloat32, {rows, kFapCount}, [&plan](SharedNpyFile& file) {
         forClipRows(plan, [&](std::uint64_t row, const Clip& clip) {
           file.write<float>(row * kFapCount, clip.values);
         });
       }});
  specs.push_back({"masks.npy", NpyDtype::kBool, {rows, kFapCount}, [&plan](SharedNpyFile& file) {
                     forClipRows(plan, [&](std::uint64_t row, const Clip& clip) {
                       const std::size_t n = static_cast<std::size_t>(clip.frames) * kFapCount;
                       file.write<bool>(row * kFapCount, std::span(maskValues(clip).get(), n));
                     });
                   }});
  specs.push_back(
      {"visemes.npy", NpyDtype::kFloat32, {rows, kVisemeFields}, [&plan](SharedNpyFile& file) {
         forClipRows(plan, [&](std::uint64_t row, const Clip& clip) {
           file.write<float>(row * kVisemeFields, fieldRows<kVisemeFields>(clip, &Clip::viseme));
         });
       }});
  specs.push_back({"expressions.npy",
                   NpyDtype::kFloat32,
                   {rows, kExpressionFields},
                   [&plan](SharedNpyFile& file) {
                     forClipRows(plan, [&](std::uint64_t row, const Clip& clip) {
                       file.write<float>(row * kExpressionFields,
                                         fieldRows<kExpressionFields>(clip, &Clip::expression));
                     });
                   }});
  specs.push_back({"clip_frames.npy", NpyDtype::kInt32, {clips}, [&plan](SharedNpyFile& file) {
                     file.write<std::int32_t>(0, clipFrames(plan));
                   }});
  specs.push_back({"clip_offsets.npy", NpyDtype::kInt64, {clips + 1}, [&plan](SharedNpyFile& file) {
                     const std::vector<std::uint64_t> offsets = rowOffsets(clipFrames(plan));
                     file.write<std::int64_t>(
                         0, std::vector<std::int64_t>(offsets.begin(), offsets.end()));
                   }});
}

// Every array of the layout, outputs.npy first (written during the run, so nothing to fill).
std::vector<ArraySpec> arraySpecs(const JobPlan& plan, const std::vector<std::uint64_t>& jobRows) {
  std::vector<ArraySpec> specs;
  specs.push_back({kOutputsArray.data(),  // a literal: NUL-terminated
                   NpyDtype::kFloat32,
                   {jobRows.back(), affectedFaps().size()},
                   [](SharedNpyFile&) {}});
  addJobArrays(specs, plan, jobRows);
  const std::size_t first = specs.size();
  addClipArrays(specs, plan);
  for (std::size_t i = first; i < specs.size(); ++i) specs[i].perClip = true;
  return specs;
}

std::vector<std::uint64_t> jobRowOffsets(const JobPlan& plan) {
  return rowOffsets(jobFrames(plan, 0, plan.jobs.size()));
}

// The clips, the columns and every array's dtype and shape, for dataset.json.
nlohmann::ordered_json layoutJson(const JobPlan& plan) {
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < plan.clips.size(); ++c) {
    clips.push_back({{"index", c},
                     {"path", plan.paths[c]},
                     {"name", plan.clipNames[c]},
                     {"fps", plan.clips[c].fps},
                     {"frames", plan.clips[c].frames}});
  }
  std::vector<int> all(kFapCount);
  for (int fap = 1; fap <= kFapCount; ++fap) all[fap - 1] = fap;
  nlohmann::ordered_json arrays = nlohmann::ordered_json::object();
  for (const ArraySpec& spec : arraySpecs(plan, jobRowOffsets(plan))) {
    arrays[spec.name] = {{"dtype", npyDescr(spec.dtype)}, {"shape", spec.shape}};
  }
  const std::size_t rowBytes = affectedFaps().size() * sizeof(float);
  return {{"jobs", plan.jobs.size()},
          {"clips", clips},
          {"columns", {{"inputs", fapColumns(all)}, {"outputs", fapColumns(affectedFaps())}}},
          {"bytes_per_job", {{"per_frame", rowBytes}, {"fixed", 4 * 4 + 4 + 4 + 8}}},
          {"arrays", arrays}};
}

// The arrays of the layout that are (`perClip`) or are not the clips' own, opened or created.
std::vector<SharedNpyFile> openArrays(const Directory& staging, const JobPlan& plan,
                                      const std::vector<std::uint64_t>& jobRows, bool perClip) {
  std::vector<SharedNpyFile> arrays;
  for (ArraySpec& spec : arraySpecs(plan, jobRows)) {
    if (spec.perClip != perClip) continue;
    arrays.push_back(SharedNpyFile::openOrCreate(staging, spec.name, spec.dtype,
                                                 std::move(spec.shape), spec.fill));
  }
  return arrays;
}

}  // namespace

void checkNpyOutputs(const std::string& dir, std::span<const std::string> inputs) {
  const std::vector<std::string> staging{std::string(kStagingDir)};
  checkOutputDirectory(dir, inputs, staging);
  std::vector<std::string> names{std::string(kDatasetFile)};
  const JobPlan none;  // the names of the arrays do not depend on the plan
  const std::vector<std::uint64_t> noRows{0};
  for (const ArraySpec& spec : arraySpecs(none, noRows)) names.emplace_back(spec.name);
  checkOutputFilesIn(dir, names);
}

std::string npyDatasetJson(const JobPlan& plan, const nlohmann::ordered_json& description) {
  nlohmann::ordered_json dataset{{"schema", "facemote-dataset"},
                                 {"schema_version", kDatasetSchemaVersion}};
  dataset.update(description);
  dataset.update(layoutJson(plan));
  return dataset.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

NpyStaging::NpyStaging(const Directory& staging, const JobPlan& plan)
    : jobRows_(jobRowOffsets(plan)),
      arrays_(openArrays(staging, plan, jobRows_, false)),
      rows_(arrays_.front().stream()),
      clipLayout_([this, &staging, &plan] {
        try {
          clipArrays_ = openArrays(staging, plan, jobRows_, true);
        } catch (...) {
          clipFailure_ = std::current_exception();
        }
      }) {}

void NpyStaging::waitForClipArrays() {
  if (clipLayout_.joinable()) clipLayout_.join();
  if (clipFailure_) std::rethrow_exception(clipFailure_);
}

void NpyStaging::writeJob(std::size_t job, std::span<const float> values,
                          const std::function<void(std::span<const float>)>& written) {
  if (values.size() != (jobRows_[job + 1] - jobRows_[job]) * affectedFaps().size())
    throw std::logic_error("job " + std::to_string(job) + ": output frames differ from its clip");
  const std::uint64_t first = jobRows_[job] * affectedFaps().size();
  for (std::size_t at = 0; at < values.size(); at += kPieceValues) {
    const std::span<const float> piece =
        values.subspan(at, std::min(kPieceValues, values.size() - at));
    rows_.write(arrays_.front().byteOffsetOf(first + at, piece.size()),
                {reinterpret_cast<const char*>(piece.data()), piece.size() * sizeof(float)});
    if (written) written(piece);
  }
}

bool NpyStaging::holds(std::size_t job, const std::string& hash) const {
  return rowsHold(arrays_.front(), jobRows_[job], jobRows_[job + 1] - jobRows_[job], hash);
}

NpyDatasetSink::NpyDatasetSink(NpyStaging& arrays, const Directory& staging, const JobPlan& plan,
                               const OutputRows& rows, const std::string& journal, bool append,
                               std::size_t expected, JobHashTally& listed)
    : arrays_(arrays),
      plan_(plan),
      rows_(rows),
      journal_(append && existsAt(staging, journal) ? AppendFile::openExisting(staging, journal)
                                                    : AppendFile::create(staging, journal)),
      expected_(expected),
      listed_(listed),
      writer_([this] { writeLoop(); }) {}

NpyDatasetSink::~NpyDatasetSink() {
  close();
}

void NpyDatasetSink::write(std::size_t job, const Clip& out) {
  std::vector<float> values;
  {
    const std::lock_guard lock(mutex_);
    if (failure_) std::rethrow_exception(failure_);
    if (!spare_.empty()) {
      values = std::move(spare_.back());
      spare_.pop_back();
      spareBytes_ -= values.capacity() * sizeof(float);
    }
  }
  rows_.make(plan_.jobs[job].clip, out, values);  // the one copy, on the backend's thread
  const std::size_t bytes = values.size() * sizeof(float);
  std::unique_lock lock(mutex_);
  const auto room = [&] {  // bounded: one job at least, else kMaxQueuedBytes
    return failure_ || queue_.empty() || queuedBytes_ + bytes <= kMaxQueuedBytes;
  };
  if (!room()) {
    producerWaits_ = true;  // the writer wakes for it (worthWaking)
    if (writerWaits_) changed_.notify_all();
    changed_.wait(lock, room);
    producerWaits_ = false;
  }
  if (failure_) std::rethrow_exception(failure_);
  queue_.push_back({job, std::move(values)});
  queuedBytes_ += bytes;
  if (writerWaits_ && worthWaking()) changed_.notify_all();
}

std::optional<NpyDatasetSink::Queued> NpyDatasetSink::next() {
  std::unique_lock lock(mutex_);
  writerWaits_ = true;
  changed_.wait(lock, [&] { return closing_ || worthWaking(); });
  writerWaits_ = false;
  if (queue_.empty()) return std::nullopt;
  Queued queued = std::move(queue_.front());
  queue_.pop_front();
  return queued;
}

bool NpyDatasetSink::worthWaking() const {
  return queue_.size() >= kWakeJobs ||
         (!queue_.empty() && (queuedBytes_ >= kWakeBytes || producerWaits_));
}

void NpyDatasetSink::writeLoop() {
  try {
    while (std::optional<Queued> queued = next()) {
      writeRows(*queued);
      const std::lock_guard lock(mutex_);
      queuedBytes_ -= queued->values.size() * sizeof(float);
      const std::size_t bytes = queued->values.capacity() * sizeof(float);
      if (spareBytes_ + bytes <= kMaxQueuedBytes) {  // reused: no allocation, zeroing or faults
        spareBytes_ += bytes;
        spare_.push_back(std::move(queued->values));
      }
      if (producerWaits_) changed_.notify_all();
    }
  } catch (...) {
    const std::lock_guard lock(mutex_);
    failure_ = std::current_exception();
    queue_.clear();
    changed_.notify_all();
  }
}

void NpyDatasetSink::writeRows(Queued& queued) {
  // Hashed a piece at a time as it is written: the hash reads each piece from cache, just copied.
  hasher_.reset();  // one state for every job: no allocation a job
  arrays_.writeJob(queued.job, queued.values, [this](std::span<const float> piece) {
    hasher_.update({reinterpret_cast<const char*>(piece.data()), piece.size() * sizeof(float)});
  });
  unsentBytes_ += queued.values.size() * sizeof(float);
  if (unsentBytes_ >= kWritebackBytes) {
    arrays_.startWriteback();
    unsentBytes_ = 0;
  }
  std::string hash = hasher_.hash();
  std::string line = npyJournalLine(queued.job, hash);
  journal_.reserve(line.size());  // the line will fit, however full the disk gets
  waiting_.push_back({std::move(line), std::move(hash), queued.job});
  if (waiting_.size() >= kBatch) flush();
}

void NpyDatasetSink::close() {
  {
    const std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (writer_.joinable()) writer_.join();
}

void NpyDatasetSink::flush() {
  if (waiting_.empty()) return;
  arrays_.sync();  // the rows first: a listed job's rows are on disk
  unsentBytes_ = 0;
  std::string lines;
  for (const Waiting& entry : waiting_) lines += entry.line;
  journal_.append(lines);
  for (const Waiting& entry : waiting_) {
    samples_ += jobSamples(plan_, entry.job);
    listed_.add(entry.job, entry.hash);
  }
  finished_ += waiting_.size();
  waiting_.clear();
}

void NpyDatasetSink::complete() {
  close();
  if (failure_) std::rethrow_exception(failure_);
  flush();
  if (finished_ != expected_) {
    throw std::logic_error("internal error: the dataset holds " + std::to_string(finished_) +
                           " of the " + std::to_string(expected_) +
                           " jobs it should; it is not put in place");
  }
  // Before this shard may end or the finish begin; a failure stops the run as the rows' would,
  // every job written kept.
  arrays_.waitForClipArrays();
}

void NpyDatasetSink::keepFinished() {
  close();
  flush();
}

std::string NpyDatasetSink::keptWhere() const {
  return "kept in " + journal_.path() + " (add --resume to continue)";
}

}  // namespace facemote::cli
