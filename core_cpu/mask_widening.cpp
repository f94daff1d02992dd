#include "core_cpu/mask_widening.h"

#include <array>
#include <cmath>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/frame_mask.h"

namespace facemote {
MaskPolicy parseMaskPolicy(std::string_view text, std::string_view option) {
  if (text == "widen") return MaskPolicy::kWiden;
  if (text == "keep") return MaskPolicy::kKeep;
  throw InputError(std::string(option) + ": expected widen or keep, got '" + std::string(text) +
                   "'");
}

Clip maskEveryAffectedFrame(const Clip& input) {
  Clip all = input;
  const FrameMask affected = affectedMask();
  for (int f = 0; f < all.frames; ++f) {  // a word at a time, not 51 bits one by one
    const std::size_t first = Clip::index(f, 1);
    all.mask.setBits(first, affected.low);
    all.mask.setBits(first + 64, affected.high);
  }
  return all;
}

FrameMask affectedMask() {
  static const FrameMask kAffected = [] {
    FrameMask bits;
    for (int fap : affectedFaps()) bits.set(fap);
    return bits;
  }();
  return kAffected;
}

Clip widenMasks(const Clip& input, const Clip& computed) {
  Clip out = computed;
  MaskWidening widening;
  std::array<float, kFapCount> inputWritten{};
  std::array<float, kFapCount> computedWritten{};
  std::array<float, kFapCount> held{};  // each FAP's last masked-in value, 0 before the first
  for (int f = 0; f < input.frames; ++f) {
    const float* inputRow = &input.values[Clip::index(f, 1)];
    const float* computedRow = &computed.values[Clip::index(f, 1)];
    for (int k = 0; k < kFapCount; ++k) {
      inputWritten[k] = writtenValue(inputRow[k]);
      computedWritten[k] = writtenValue(computedRow[k]);
    }
    const FrameMask in = widening.next(
        frameMask(input, f), differingValues(computedWritten.data(), inputWritten.data()));
    for (const FapInfo& info : fapTable()) {
      if (!info.affected) continue;
      const int k = info.number - 1;
      const bool masked = in.has(info.number);
      out.setMasked(f, info.number, masked);
      if (masked) held[k] = computedRow[k];
      out.value(f, info.number) = held[k];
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
  inner_->runUnheld(clips, jobs, model, sink);
}

}  // namespace facemote
