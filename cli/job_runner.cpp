#include "cli/job_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "core_cpu/directory.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/phase_trace.h"
#include "core_cpu/text_format.h"

namespace facemote::cli {
namespace {

int affectedFapCount() {
  const auto& table = fapTable();
  return static_cast<int>(
      std::count_if(table.begin(), table.end(), [](const FapInfo& f) { return f.affected; }));
}

// The sink, made after validation; a full disk while it creates DIR is a runtime failure.
std::unique_ptr<OutputSink> makeSinkOrReport(const SinkFactory& makeSink, const RunHooks& hooks) {
  try {
    return makeSink();
  } catch (const IoError& e) {
    if (!e.diskFull()) throw;
    throw std::runtime_error("the disk holding " + hooks.outputDir + " is full: " + e.what());
  }
}

// The error of a run that stopped: whether the disk is full, how many jobs are kept where, and
// what stopped it.
[[noreturn]] void reportStop(const std::string& reason, bool diskFull, const RunHooks& hooks,
                             const OutputSink& sink, std::size_t jobs) {
  throw std::runtime_error(hooks.command + " stopped" +
                           (diskFull ? ", the disk holding " + hooks.outputDir + " is full" : "") +
                           ": " + std::to_string(sink.finished()) + " of " + std::to_string(jobs) +
                           " jobs finished, " + sink.keptWhere() + ": " + reason);
}

// The jobs to hand the backend, and for each its index in the plan.
struct Selection {
  std::vector<Job> jobs;
  std::vector<std::size_t> planIndex;
};

Selection selectJobs(const JobPlan& plan, const RunHooks& hooks) {
  Selection selection;
  if (!hooks.select) {
    selection.jobs = plan.jobs;
    return selection;
  }
  selection.planIndex = *hooks.select;
  selection.jobs.reserve(selection.planIndex.size());
  for (std::size_t job : selection.planIndex) {
    if (job >= plan.jobs.size()) throw std::logic_error("selected job out of the plan");
    selection.jobs.push_back(plan.jobs[job]);
  }
  return selection;
}

// Which of the selection the backend has delivered: each job once, and all of them before the
// sink may complete (a backend that drops or repeats a job is a bug, never a dataset).
class DeliveryCheck {
 public:
  explicit DeliveryCheck(std::size_t jobs) : delivered_(jobs, false) {}
  void take(std::size_t index, std::size_t job) {
    if (index >= delivered_.size() || delivered_[index]) {
      throw std::logic_error("internal error: the backend delivered job " + std::to_string(job) +
                             (index >= delivered_.size() ? ", which was not selected" : " twice"));
    }
    delivered_[index] = true;
    ++count_;
  }
  void requireAll(const Selection& selection) const {
    if (count_ == delivered_.size()) return;
    const std::size_t first = static_cast<std::size_t>(
        std::find(delivered_.begin(), delivered_.end(), false) - delivered_.begin());
    throw std::logic_error(
        "internal error: the backend delivered " + std::to_string(count_) + " of " +
        std::to_string(delivered_.size()) + " jobs (job " +
        std::to_string(selection.planIndex.empty() ? first : selection.planIndex[first]) +
        " never came); nothing is marked complete");
  }

 private:
  std::vector<bool> delivered_;
  std::size_t count_ = 0;
};

}  // namespace

double jobSamples(const JobPlan& plan, std::size_t job) {
  static const int kAffected = affectedFapCount();
  return static_cast<double>(plan.clips[plan.jobs[job].clip].frames) * kAffected;
}

void runJobs(const JobPlan& plan, Backend& backend, const Model& model, const SinkFactory& makeSink,
             const RunHooks& hooks) {
  // validateJobs checks the clips too, but names them by index.
  for (std::size_t c = 0; c < plan.clips.size(); ++c)
    validateClip(plan.clips[c], model, plan.paths[c]);
  const Selection selection = selectJobs(plan, hooks);
  validateJobs(plan.clips, selection.jobs, model);
  tracePhase("jobs validated");
  const std::unique_ptr<OutputSink> sink = makeSinkOrReport(makeSink, hooks);
  const auto start = std::chrono::steady_clock::now();
  std::size_t handed = 0;
  double handedSamples = 0;
  DeliveryCheck delivery(selection.jobs.size());
  try {
    backend.run(plan.clips, selection.jobs, model, [&](std::size_t index, const Clip& out) {
      const std::size_t job =
          hooks.select && index < selection.planIndex.size() ? selection.planIndex[index] : index;
      delivery.take(index, job);
      sink->write(job, out);
      if (handed == 0) tracePhase("first output written");
      ++handed;
      handedSamples += jobSamples(plan, job);
      if (hooks.progress) hooks.progress(handed, selection.jobs.size(), handedSamples);
    });
    delivery.requireAll(selection);
    tracePhase("last output written");
    sink->complete();
    tracePhase("outputs complete");
  } catch (const std::exception& e) {
    // The outputs already written land (and are counted) before the failure is reported.
    std::string reason = e.what();
    bool diskFull = isDiskFull(e);
    try {
      sink->keepFinished();
    } catch (const std::exception& landing) {
      reason += "; then " + std::string(landing.what());
      diskFull = diskFull || isDiskFull(landing);
    }
    if (hooks.ended) hooks.ended();
    reportStop(reason, diskFull, hooks, *sink, selection.jobs.size());
  }
  if (hooks.ended) hooks.ended();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "%s: %s, %.0f samples, %.3f s, %.3g samples/s, backend %s\n",
               hooks.command.c_str(), countText(selection.jobs.size(), "job").c_str(),
               sink->samples(), seconds, seconds > 0 ? sink->samples() / seconds : 0.0,
               backend.name().c_str());
}

}  // namespace facemote::cli
