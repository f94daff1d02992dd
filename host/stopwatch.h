#pragma once
// The profile's host times (StageProfile, host/vulkan_options.h).
#include <chrono>

namespace facemote::vk {

// Nanoseconds since `start`.
inline double nsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace facemote::vk
