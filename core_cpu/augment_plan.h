#pragma once
// The jobs of `facemote augment` (docs/datasets.md): every clip under N drawn parameter sets,
// one design shared by all clips, or (`--per-clip`) one per clip keyed by the clip's name.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/design.h"

namespace facemote {

// Clip-major: job `c * design.count + s` is clip c under set s. Shared: set s is drawDesign's s
// for every clip; per clip: drawClipDesign(design, clipNames[c])'s s, so a clip's jobs depend on
// its name only, never on the other clips or their order. Throws InputError for a design out of
// bounds, or when the jobs would be more than kMaxSweepJobs.
std::vector<Job> augmentJobs(const Design& design, std::span<const std::string> clipNames,
                             bool perClip);

// The file stem of set `set` of `count`: its index, zero-padded to the digits of count - 1
// ("042" of 1000), so names sort in set order.
std::string augmentSetName(std::size_t set, std::size_t count);

}  // namespace facemote
