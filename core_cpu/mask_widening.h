#pragma once
// Output masks that every player reads the same (docs/algorithm.md, "Masks of the output"): a FAP
// masked in only while it moves loses what Sustained and Free spread outside those frames, and a
// holding player (MPEG-4) then keeps the last spread value while a zero-when-masked-out player
// (Xface) drops to 0. Widening the mask to the frames where the output differs from the input,
// until it returns to it, makes both show the modified movement and then the input again.
#include <memory>
#include <span>
#include <string_view>

#include "core_cpu/batch.h"

namespace facemote {

// `--masks`: widen (the default) or keep the input's masks as they are.
enum class MaskPolicy { kWiden, kKeep };
// "widen" or "keep"; throws InputError naming `option` otherwise.
MaskPolicy parseMaskPolicy(std::string_view text, std::string_view option);

// `input` with every affected FAP masked in on every frame (values unchanged: they hold already),
// so that a backend returns its computed value at every frame instead of holding.
Clip maskEveryAffectedFrame(const Clip& input);
// The output of `input`'s job from `computed` (that job run on maskEveryAffectedFrame(input)):
// each affected FAP is masked in where `input` masks it in, where its written integer differs from
// the input's there, and on the frame after such a run (the output has returned to the input, so
// a holding player holds the input's value); masked-out values hold, as in any Clip. Neutral and
// any job that changes no written value return `input`'s masks.
Clip widenMasks(const Clip& input, const Clip& computed);

// A backend whose outputs have widened masks: runs `inner` as on the clips with every affected
// frame masked in (its runUnheld) and applies widenMasks to each output, on the CPU, whatever
// `inner` is.
class WidenedMasksBackend final : public Backend {
 public:
  explicit WidenedMasksBackend(std::unique_ptr<Backend> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  const Backend& inner() const { return *inner_; }
  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink) override;
  // As run(), but hands each output as `inner` computed it (runUnheld: its values are the
  // result, not its masks), before widenMasks: for a sink that makes the widened values itself
  // and needs no widened clip (OutputRows, core_cpu/dataset_layout.h).
  void runComputed(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
                   const JobSink& sink);

 private:
  std::unique_ptr<Backend> inner_;
};

// The outputs of a WidenedMasksBackend as computed, before widenMasks (runComputed): for a sink
// that makes the widened outputs itself, without a widened clip per job (OutputRows' rows, the
// FAP text of formatOutputFap).
class ComputedOutputs final : public Backend {
 public:
  explicit ComputedOutputs(WidenedMasksBackend& widened) : widened_(widened) {}
  std::string name() const override { return widened_.name(); }
  void run(std::span<const Clip> clips, std::span<const Job> jobs, const Model& model,
           const JobSink& sink) override {
    widened_.runComputed(clips, jobs, model, sink);
  }

 private:
  WidenedMasksBackend& widened_;
};

}  // namespace facemote
