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

// Jobs run on worker threads into slots (job j in slot j % slots); a worker takes job j only once
// job j - slots has been delivered. Whichever worker finishes the next job in order hands it to
// the sink itself, then every job ready after it (one deliverer at a time, in job order), so no
// output waits for another thread to wake: on two cores a hand-off to the calling thread cost a
// wake-up a job. The calling thread only waits for the end.
class JobsAhead {
 public:
  JobsAhead(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
            const JobSink& sink, unsigned threads)
      : clips_(clips), jobs_(jobs), model_(model), sink_(sink), slots_(2 * std::size_t{threads}) {
    for (unsigned t = 0; t < threads; ++t) workers_.emplace_back([this] { work(); });
  }
  ~JobsAhead() { stop(); }  // the workers finish their job and are joined

  // Waits until every job is delivered, or rethrows the first failure in job order (a job's or
  // the sink's), after which no job is delivered.
  void wait() {
    {
      std::unique_lock lock(mutex_);
      ended_.wait(lock, [&] { return failure_ || delivered_ == jobs_.size(); });
    }
    stop();
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  struct Slot {
    Clip out;
    std::exception_ptr error;
    bool ready = false;  // under mutex_: out or error holds the slot's job
  };

  void stop() {
    {
      const std::lock_guard lock(mutex_);
      stopped_ = true;
    }
    freed_.notify_all();
    workers_.clear();  // joins
  }

  void work() {
    for (;;) {
      std::size_t j = 0;
      {
        std::unique_lock lock(mutex_);
        freed_.wait(lock, [&] {
          return stopped_ || next_ >= jobs_.size() || next_ < delivered_ + slots_.size();
        });
        if (stopped_ || next_ >= jobs_.size()) return;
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
        if (delivering_ || j != delivered_ || stopped_) continue;  // its deliverer takes it
        delivering_ = true;
      }
      deliverReady();
    }
  }

  // On the worker that holds the deliverer's role: hands the sink each job ready from
  // delivered_ on, in order; gives the role up at the first job not ready.
  void deliverReady() {
    for (;;) {
      Slot* slot = nullptr;
      {
        const std::lock_guard lock(mutex_);
        if (delivered_ < jobs_.size()) slot = &slots_[delivered_ % slots_.size()];
        if (!slot || !slot->ready || stopped_) {
          delivering_ = false;
          return;
        }
      }
      std::exception_ptr failure = slot->error;
      if (!failure) {
        try {
          sink_(delivered_, slot->out);  // delivered_ changes only on this thread now
        } catch (...) {
          failure = std::current_exception();
        }
      }
      {
        const std::lock_guard lock(mutex_);
        if (failure) {
          failure_ = failure;
          stopped_ = true;
          delivering_ = false;
        } else {
          slot->ready = false;
          ++delivered_;
        }
      }
      if (failure || delivered_ == jobs_.size()) {
        ended_.notify_all();
        freed_.notify_all();
        return;
      }
      freed_.notify_one();  // a worker may be waiting for the slot
    }
  }

  std::span<const Clip> clips_;
  std::span<const Job> jobs_;
  const Model& model_;
  const JobSink& sink_;
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::condition_variable freed_;  // a slot freed, or the run stopped: for the workers
  std::condition_variable ended_;  // every job delivered, or a failure: for the caller
  std::size_t next_ = 0;           // the next job a worker takes
  std::size_t delivered_ = 0;      // the jobs handed to the sink
  bool delivering_ = false;        // a worker holds the deliverer's role
  bool stopped_ = false;
  std::exception_ptr failure_;         // under mutex_ until the workers are joined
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
    JobsAhead(clips, jobs, model, sink, threads_).wait();
    return;
  }
  Clip out;  // one output's buffers for every job
  for (size_t j = 0; j < jobs.size(); ++j) {
    modifyJob(clips, jobs, j, model, out);
    sink(j, out);
  }
}

}  // namespace facemote
