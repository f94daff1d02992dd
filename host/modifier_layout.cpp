// Keeps the C++ view of shaders/modifier_layout.h honest: std430 puts these scalar-only structs
// at 4-byte alignment with no padding, so their sizes must be the sums of their members.
#include "shaders/modifier_layout.h"

#include <cstddef>

namespace facemote::gpu {

static_assert(sizeof(JobDesc) == 24 * 4);
// shaders/modifier_common.glsl's loadJob reads a JobDesc as six uvec4s, by these word offsets.
static_assert(offsetof(JobDesc, firstChannel) == 4 * 4 && offsetof(JobDesc, space) == 8 * 4);
static_assert(offsetof(JobDesc, radius) == 12 * 4 && offsetof(JobDesc, cyclesHi) == 14 * 4);
static_assert(offsetof(JobDesc, cyclesLo) == 17 * 4 && offsetof(JobDesc, fused) == 20 * 4);
static_assert(offsetof(JobDesc, sustainFrom) == 21 * 4);
static_assert(sizeof(ChannelStats) == 4 * 4);
static_assert(sizeof(PassConstants) == 4 * 4);
static_assert(sizeof(ModelTables) == 4 * (2 * kChannels * kElements + 4 * kChannels + 7));
static_assert(sizeof(PassConstants) <= 128, "push constants must fit the guaranteed 128 bytes");

}  // namespace facemote::gpu
