#include "core_cpu/batch.h"

#include <thread>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/mask_widening.h"
#include "core_cpu/ordered_ahead.h"
#include "core_cpu/parallel_items.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

// Job j's output into `out` (its buffers reused); an error names the job.
void modifyJob(std::span<const Clip> clips, std::span<const Job> jobs, std::size_t j,
               const Model& model, Holding holding, Clip& out) {
  try {
    modifyValidatedClip(clips[jobs[j].clip], jobs[j].effort, model, out, holding);
  } catch (const InputError& e) {  // what validateJobs cannot see: name the job
    throw InputError("job " + std::to_string(j) + " (clip " + std::to_string(jobs[j].clip) +
                     "): " + e.what());
  }
}

}  // namespace

void validateJobs(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model) {
  if (model.ranges) validateCaricature(model.ranges->caricature);
  for (size_t c = 0; c < clips.size(); ++c)
    validateClip(clips[c], model, "clip " + std::to_string(c));
  for (size_t j = 0; j < jobs.size(); ++j) {
    const std::string what = "job " + std::to_string(j);
    if (jobs[j].clip >= clips.size()) {
      throw InputError(what + ": clip index " + std::to_string(jobs[j].clip) +
                       ", but the batch has " + countText(clips.size(), "clip"));
    }
    validate(jobs[j].effort, what);
  }
}

void Backend::runUnheld(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                        const JobSink& sink) {
  std::vector<Clip> everyFrame(clips.size());
  forEachItem(clips.size(), std::thread::hardware_concurrency(),
              [&](std::size_t c) { everyFrame[c] = maskEveryAffectedFrame(clips[c]); });
  run(everyFrame, jobs, model, sink);
}

void CpuBackend::run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                     const JobSink& sink) {
  runHolding(clips, jobs, model, Holding::kMaskedOut, sink);
}

void CpuBackend::runUnheld(std::span<const Clip> clips, std::span<const Job> jobs,
                           const Model& model, const JobSink& sink) {
  runHolding(clips, jobs, model, Holding::kNone, sink);
}

void CpuBackend::runHolding(std::span<const Clip> clips, std::span<const Job> jobs,
                            const Model& model, Holding holding, const JobSink& sink) {
  validateJobs(clips, jobs, model);  // every clip once, not once per job
  if (threads_ > 1 && jobs.size() > 1) {
    std::vector<Clip> outputs(2 * std::size_t{threads_});  // at most 2 x threads waiting
    OrderedAhead<Clip>(
        jobs.size(), outputs, threads_,
        [&](std::size_t j, Clip& out) { modifyJob(clips, jobs, j, model, holding, out); },
        [&](std::size_t j, Clip& out) { sink(j, out); })
        .wait();
    return;
  }
  Clip out;  // one output's buffers for every job
  for (size_t j = 0; j < jobs.size(); ++j) {
    modifyJob(clips, jobs, j, model, holding, out);
    sink(j, out);
  }
}

}  // namespace facemote
