#pragma once
// The batch interface every backend implements: many (clip, parameters) jobs over one model.
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "core_cpu/clip.h"
#include "core_cpu/effort.h"
#include "core_cpu/modifier.h"

namespace facemote {

// One output: clip `clip` (an index into the batch's clips) under `effort`.
struct Job {
  uint32_t clip = 0;
  Effort effort;
};

// Receives job `job`'s output, once per job, in any order, one call at a time (not always on the
// thread that called Backend::run); the clip is only valid during the call, so a backend can
// stream outputs in bounded memory.
using JobSink = std::function<void(size_t job, const Clip& out)>;

class Backend {
 public:
  virtual ~Backend() = default;
  // "cpu", "vulkan", ...
  virtual std::string name() const = 0;
  // Runs every job; each output equals modifyClip(clips[job.clip], job.effort, model) within the
  // backend's tolerance (docs/conformance.md). Validates all jobs before running any.
  virtual void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                   const JobSink& sink) = 0;
  // As run() on maskEveryAffectedFrame of each clip (core_cpu/mask_widening.h), for a sink that
  // reads only the outputs' values (--masks widen makes the masks from them and the input): no
  // masked-out frame holds, every affected value is the modifier's own. The outputs' masks are
  // not part of the result (the CPU and Vulkan backends leave the input's: they do not copy the
  // clips to change them; this default does, and runs run() on the copies).
  virtual void runUnheld(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                         const JobSink& sink);
};

// Throws InputError naming the first bad job ("job 3: clip index 7, but the batch has 2 clips";
// "job 3: time = 2 is outside [-1, 1]"), a clip validateClip refuses ("clip 1: fps ..."),
// or a bad caricature factor.
void validateJobs(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model);

// The scalar reference: each job exactly modifyClip. With `threads` > 1 that many threads
// compute jobs ahead of the sink (at most 2 x threads outputs waiting), each job still the same
// scalar code, so the outputs are the same; the sink gets every job in order, one call at a
// time, on whichever of those threads finished the next job (no hand-off to the calling thread,
// which waits), and a job's error comes after every job before it, as with one thread.
class CpuBackend final : public Backend {
 public:
  explicit CpuBackend(unsigned threads = 1) : threads_(threads > 1 ? threads : 1) {}
  std::string name() const override { return "cpu"; }
  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink) override;
  void runUnheld(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                 const JobSink& sink) override;

 private:
  void runHolding(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                  Holding holding, const JobSink& sink);
  unsigned threads_;
};

}  // namespace facemote
