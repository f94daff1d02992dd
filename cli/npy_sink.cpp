#include "cli/npy_sink.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "cli/fap_sink.h"
#include "core_cpu/dataset_layout.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/output_guard.h"

namespace facemote::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDatasetJson = "dataset.json";
// Per job, per clip: the arrays, in the order they are created and landed.
constexpr std::array<const char*, 11> kArrays{
    "outputs.npy",     "params.npy",      "job_clip.npy",    "job_frames.npy",
    "job_offsets.npy", "inputs.npy",      "masks.npy",       "visemes.npy",
    "expressions.npy", "clip_frames.npy", "clip_offsets.npy"};
// Jobs whose parameters, clips and frames are written at once while laying out the arrays.
constexpr std::size_t kJobBlock = 65536;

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

}  // namespace

void checkNpyOutputs(const std::string& dir, std::span<const std::string> inputs) {
  checkOutputDirectory(dir, inputs, {});
  std::error_code ec;
  if (fs::exists(fs::symlink_status(fs::path(dir) / kDatasetJson, ec))) {
    throw InputError(dir, 0,
                     "already holds a dataset (dataset.json); give a new or dataset-free "
                     "directory");
  }
  std::vector<std::string> names(kArrays.begin(), kArrays.end());
  names.push_back(kDatasetJson);
  checkOutputFilesIn(dir, names);
}

NpyDatasetSink::NpyDatasetSink(const std::string& dir, const JobPlan& plan,
                               nlohmann::ordered_json description)
    : plan_(plan), dir_(dir), description_(std::move(description)) {
  createOutputDirectories(dir, {});
  const std::vector<int> frames = jobFrames(plan, 0, plan.jobs.size());
  jobRows_ = rowOffsets(frames);
  const std::uint64_t jobs = plan.jobs.size();
  const std::uint64_t clips = plan.clips.size();
  const std::uint64_t clipRows = rowOffsets(clipFrames(plan)).back();
  const std::uint64_t columns = affectedFaps().size();
  const auto add = [&](const char* name, NpyDtype dtype, std::vector<std::uint64_t> shape) {
    arrays_.emplace_back((fs::path(dir) / name).string(), dtype, std::move(shape));
  };
  add(kArrays[0], NpyDtype::kFloat32, {jobRows_.back(), columns});
  add(kArrays[1], NpyDtype::kFloat32, {jobs, 4});
  add(kArrays[2], NpyDtype::kInt32, {jobs});
  add(kArrays[3], NpyDtype::kInt32, {jobs});
  add(kArrays[4], NpyDtype::kInt64, {jobs + 1});
  add(kArrays[5], NpyDtype::kFloat32, {clipRows, kFapCount});
  add(kArrays[6], NpyDtype::kBool, {clipRows, kFapCount});
  add(kArrays[7], NpyDtype::kFloat32, {clipRows, kVisemeFields});
  add(kArrays[8], NpyDtype::kFloat32, {clipRows, kExpressionFields});
  add(kArrays[9], NpyDtype::kInt32, {clips});
  add(kArrays[10], NpyDtype::kInt64, {clips + 1});
  writeJobArrays();
  writeClipArrays();
}

NpyDatasetSink::~NpyDatasetSink() = default;

NpyFileWriter& NpyDatasetSink::array(const std::string& name) {
  const auto it = std::find_if(arrays_.begin(), arrays_.end(), [&](const NpyFileWriter& a) {
    return fs::path(a.path()).filename() == name;
  });
  if (it == arrays_.end()) throw std::logic_error("no array " + name);
  return *it;
}

// The parameters, clip and frames of every job, a block at a time, and the offsets.
void NpyDatasetSink::writeJobArrays() {
  for (std::size_t first = 0; first < plan_.jobs.size(); first += kJobBlock) {
    const std::size_t count = std::min(kJobBlock, plan_.jobs.size() - first);
    std::vector<float> params;
    std::vector<std::int32_t> clips;
    for (std::size_t j = first; j < first + count; ++j) {
      const Effort& e = plan_.jobs[j].effort;
      params.insert(params.end(), {e.space, e.weight, e.time, e.flow});
      clips.push_back(static_cast<std::int32_t>(plan_.jobs[j].clip));
    }
    const std::vector<int> frames = jobFrames(plan_, first, count);
    array("params.npy").write<float>(first * 4, params);
    array("job_clip.npy").write<std::int32_t>(first, clips);
    array("job_frames.npy").write<std::int32_t>(first, frames);
  }
  std::vector<std::int64_t> offsets(jobRows_.begin(), jobRows_.end());
  array("job_offsets.npy").write<std::int64_t>(0, offsets);
}

// Each input clip once: its values, masks, FAP 1/2 fields, frames and offsets.
void NpyDatasetSink::writeClipArrays() {
  const std::vector<int> frames = clipFrames(plan_);
  const std::vector<std::uint64_t> rows = rowOffsets(frames);
  for (std::size_t c = 0; c < plan_.clips.size(); ++c) {
    const Clip& clip = plan_.clips[c];
    const std::size_t n = static_cast<std::size_t>(clip.frames) * kFapCount;
    array("inputs.npy").write<float>(rows[c] * kFapCount, clip.values);
    array("masks.npy").write<bool>(rows[c] * kFapCount, std::span(maskValues(clip).get(), n));
    std::vector<float> visemes;
    std::vector<float> expressions;
    for (int f = 0; f < clip.frames; ++f) {
      const VisemeFields v = clip.viseme(f);
      const ExpressionFields x = clip.expression(f);
      visemes.insert(visemes.end(), v.begin(), v.end());
      expressions.insert(expressions.end(), x.begin(), x.end());
    }
    array("visemes.npy").write<float>(rows[c] * kVisemeFields, visemes);
    array("expressions.npy").write<float>(rows[c] * kExpressionFields, expressions);
  }
  array("clip_frames.npy").write<std::int32_t>(0, frames);
  std::vector<std::int64_t> offsets(rows.begin(), rows.end());
  array("clip_offsets.npy").write<std::int64_t>(0, offsets);
}

void NpyDatasetSink::write(std::size_t job, const Clip& out) {
  if (static_cast<std::uint64_t>(out.frames) != jobRows_[job + 1] - jobRows_[job])
    throw std::logic_error("job " + std::to_string(job) + ": output frames differ from its clip");
  arrays_.front().write<float>(jobRows_[job] * affectedFaps().size(), affectedValues(out));
  ++written_;
  samples_ += jobSamples(plan_, job);
}

void NpyDatasetSink::complete() {
  for (NpyFileWriter& a : arrays_) a.commit();
  nlohmann::ordered_json dataset{{"schema", "facemote-dataset"},
                                 {"schema_version", kDatasetSchemaVersion}};
  dataset.update(description_);
  dataset.update(layoutJson());
  // Last: its presence says every array is in place.
  writeFileAtomic((fs::path(dir_) / kDatasetJson).string(),
                  dataset.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  finished_ = written_;
}

std::string NpyDatasetSink::keptWhere() const {
  return "none kept in " + dir_ + " (a NumPy dataset lands whole or not at all)";
}

// The clips, the columns and every array's dtype and shape, for dataset.json.
nlohmann::ordered_json NpyDatasetSink::layoutJson() const {
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < plan_.clips.size(); ++c) {
    clips.push_back({{"index", c},
                     {"path", plan_.paths[c]},
                     {"name", plan_.clipNames[c]},
                     {"fps", plan_.clips[c].fps},
                     {"frames", plan_.clips[c].frames}});
  }
  std::vector<int> all(kFapCount);
  for (int fap = 1; fap <= kFapCount; ++fap) all[fap - 1] = fap;
  nlohmann::ordered_json arrays = nlohmann::ordered_json::object();
  for (const NpyFileWriter& a : arrays_) {
    arrays[fs::path(a.path()).filename().string()] = {{"dtype", npyDescr(a.dtype())},
                                                      {"shape", a.shape()}};
  }
  const std::size_t rowBytes = affectedFaps().size() * sizeof(float);
  return {{"jobs", plan_.jobs.size()},
          {"clips", clips},
          {"columns", {{"inputs", fapColumns(all)}, {"outputs", fapColumns(affectedFaps())}}},
          {"bytes_per_job", {{"per_frame", rowBytes}, {"fixed", 4 * 4 + 4 + 4 + 8}}},
          {"arrays", arrays}};
}

}  // namespace facemote::cli
