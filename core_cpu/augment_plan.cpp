#include "core_cpu/augment_plan.h"

#include "core_cpu/error.h"
#include "core_cpu/sweep_plan.h"

namespace facemote {

std::vector<Job> augmentJobs(const Design& design, std::span<const std::string> clipNames,
                             bool perClip) {
  if (design.count > 0 && clipNames.size() > kMaxSweepJobs / design.count) {
    throw InputError("--count: " + std::to_string(clipNames.size()) + " clips x " +
                     std::to_string(design.count) + " sets is more than " +
                     std::to_string(kMaxSweepJobs) + " jobs");
  }
  std::vector<Effort> shared;
  if (!perClip) shared = drawDesign(design);
  std::vector<Job> jobs;
  jobs.reserve(clipNames.size() * design.count);
  for (std::size_t c = 0; c < clipNames.size(); ++c) {
    const std::vector<Effort> own =
        perClip ? drawClipDesign(design, clipNames[c]) : std::vector<Effort>{};
    for (const Effort& effort : perClip ? own : shared)
      jobs.push_back({static_cast<uint32_t>(c), effort});
  }
  return jobs;
}

std::string augmentSetName(std::size_t set, std::size_t count) {
  const std::string last = std::to_string(count > 0 ? count - 1 : 0);
  const std::string digits = std::to_string(set);
  return std::string(digits.size() < last.size() ? last.size() - digits.size() : 0, '0') + digits;
}

}  // namespace facemote
