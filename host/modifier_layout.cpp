// Keeps the C++ view of shaders/modifier_layout.h honest: std430 puts these scalar-only structs
// at 4-byte alignment with no padding, so their sizes must be the sums of their members.
#include "modifier_layout.h"

namespace facemote::gpu {

static_assert(sizeof(JobDesc) == 24 * 4);
static_assert(sizeof(ChannelStats) == 4 * 4);
static_assert(sizeof(PassConstants) == 4 * 4);
static_assert(sizeof(ModelTables) ==
              4 * (2 * kPrimaries * kElements + kChannels * kPrimaries + 5 * kChannels + 7));
static_assert(sizeof(PassConstants) <= 128, "push constants must fit the guaranteed 128 bytes");

}  // namespace facemote::gpu
