#include "core_cpu/batch.h"

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/text_format.h"

namespace facemote {
namespace {

// Job j's output into `out` (its buffers reused); an error names the job.
void modifyJob(std::span<const Clip> clips, std::span<const Job> jobs, std::size_t j,
               const Model& model, Clip& out) {
  try {
    modifyValidatedClip(clips[jobs[j].clip], jobs[j].effort, model, out);
  } catch (const InputError& e) {  // what validateJobs cannot see: name the job
    throw InputError("job " + std::to_string(j) + " (clip " + std::to_string(jobs[j].clip) +
                     "): " + e.what());
  }
}

// Jobs computed ahead on worker threads into slots (job j in slot j % slots), which the caller
// empties in job order; a worker takes job j only once job j - slots has been taken.
class JobsAhead {
 public:
  JobsAhead(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
            unsigned threads)
      : clips_(clips), jobs_(jobs), model_(model), slots_(2 * std::size_t{threads}) {
    for (unsigned t = 0; t < threads; ++t) workers_.emplace_back([this] { work(); });
  }
  ~JobsAhead() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
  }  // the workers finish their job and are joined

  // Waits for job j (the next in order), hands its output to `use`, frees its slot; rethrows
  // the job's error instead.
  template <class Use>
  void take(std::size_t j, Use&& use) {
    Slot& slot = slots_[j % slots_.size()];
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return slot.ready; });
    }
    if (slot.error) std::rethrow_exception(slot.error);
    use(slot.out);
    {
      const std::lock_guard lock(mutex_);
      slot.ready = false;
      ++taken_;
    }
    changed_.notify_all();
  }

 private:
  struct Slot {
    Clip out;
    std::exception_ptr error;
    bool ready = false;  // under mutex_: out or error holds the slot's job
  };

  void work() {
    for (;;) {
      std::size_t j = 0;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(
            lock, [&] { return stop_ || next_ >= jobs_.size() || next_ < taken_ + slots_.size(); });
        if (stop_ || next_ >= jobs_.size()) return;
        j = next_++;
      }
      Slot& slot = slots_[j % slots_.size()];
      try {
        modifyJob(clips_, jobs_, j, model_, slot.out);
      } catch (...) {
        slot.error = std::current_exception();
      }
      {
        const std::lock_guard lock(mutex_);
        slot.ready = true;
      }
      changed_.notify_all();
    }
  }

  std::span<const Clip> clips_;
  std::span<const Job> jobs_;
  const Model& model_;
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t next_ = 0;   // the next job a worker takes
  std::size_t taken_ = 0;  // the jobs the caller has taken
  bool stop_ = false;
  std::vector<std::jthread> workers_;  // last: joined before the rest is destroyed
};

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

void CpuBackend::run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                     const JobSink& sink) {
  validateJobs(clips, jobs, model);  // every clip once, not once per job
  if (threads_ > 1 && jobs.size() > 1) {
    JobsAhead ahead(clips, jobs, model, threads_);
    for (size_t j = 0; j < jobs.size(); ++j) ahead.take(j, [&](const Clip& out) { sink(j, out); });
    return;
  }
  Clip out;  // one output's buffers for every job
  for (size_t j = 0; j < jobs.size(); ++j) {
    modifyJob(clips, jobs, j, model, out);
    sink(j, out);
  }
}

}  // namespace facemote
