// Push constants of copy.comp, shared by GLSL and C++ (the static_assert keeps the sizes equal).
#ifndef FACEMOTE_SHADERS_COPY_H
#define FACEMOTE_SHADERS_COPY_H

#ifdef __cplusplus
#include <cstdint>
namespace facemote::shaders {
using uint = std::uint32_t;
#endif

// Counts and offsets are in 16-byte elements (uvec4), relative to the bound ranges.
struct CopyPush {
  uint count;      // Elements to copy.
  uint srcOffset;  // First element read.
  uint dstOffset;  // First element written.
  uint pad;
};

#ifdef __cplusplus
static_assert(sizeof(CopyPush) == 16);
inline constexpr std::uint32_t kCopyElementBytes = 16;
}  // namespace facemote::shaders
#endif

#endif
