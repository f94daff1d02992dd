#include "core_cpu/mask_widening.h"

#include <cmath>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"

namespace facemote {
MaskPolicy parseMaskPolicy(std::string_view text, std::string_view option) {
  if (text == "widen") return MaskPolicy::kWiden;
  if (text == "keep") return MaskPolicy::kKeep;
  throw InputError(std::string(option) + ": expected widen or keep, got '" + std::string(text) +
                   "'");
}

Clip maskEveryAffectedFrame(const Clip& input) {
  Clip all = input;
  for (const FapInfo& info : fapTable()) {
    if (!info.affected) continue;
    for (int f = 0; f < all.frames; ++f) all.setMasked(f, info.number, true);
  }
  return all;
}

Clip widenMasks(const Clip& input, const Clip& computed) {
  Clip out = computed;
  for (const FapInfo& info : fapTable()) {
    if (!info.affected) continue;
    const int fap = info.number;
    bool differedBefore = false;
    float held = 0.0f;
    for (int f = 0; f < input.frames; ++f) {
      const bool differs =
          writtenValue(computed.value(f, fap)) != writtenValue(input.value(f, fap));
      const bool in = input.masked(f, fap) || differs || differedBefore;  // the return frame too
      differedBefore = differs;
      out.setMasked(f, fap, in);
      if (in) held = computed.value(f, fap);
      out.value(f, fap) = held;
    }
  }
  return out;
}

void WidenedMasksBackend::run(std::span<const Clip> clips, std::span<const Job> jobs,
                              const Model& model, const JobSink& sink) {
  runComputed(clips, jobs, model, [&](std::size_t job, const Clip& computed) {
    sink(job, widenMasks(clips[jobs[job].clip], computed));
  });
}

void WidenedMasksBackend::runComputed(std::span<const Clip> clips, std::span<const Job> jobs,
                                      const Model& model, const JobSink& sink) {
  std::vector<Clip> everyFrame;
  everyFrame.reserve(clips.size());
  for (const Clip& clip : clips) everyFrame.push_back(maskEveryAffectedFrame(clip));
  inner_->run(everyFrame, jobs, model, sink);
}

}  // namespace facemote
