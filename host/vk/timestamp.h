#pragma once
// A timestamp query pool and the elapsed time between its marks.
#include <cstdint>
#include <vector>

#include <volk.h>

#include "host/vk/context.h"
#include "host/vk/handle.h"

namespace facemote::vk {

// `count` timestamp queries. Ticks are masked to the queue family's timestampValidBits and
// converted with timestampPeriod kept as a double. Move-only. Throws DeviceError when
// the compute queue has no timestamps.
class TimestampPool {
 public:
  TimestampPool(const Context& context, std::uint32_t count);

  VkQueryPool handle() const { return pool_.get(); }
  std::uint32_t count() const { return count_; }

  // All `count` ticks, masked; waits until every query is available (after the submission).
  std::vector<std::uint64_t> ticks() const;
  // Nanoseconds from tick `begin` to tick `end`; one wrap of the valid bits is handled.
  double elapsedNs(std::uint64_t begin, std::uint64_t end) const;
  // Nanoseconds from mark `first` to mark `last` (reads the results).
  double elapsedNs(std::uint32_t first, std::uint32_t last) const;

 private:
  const Context* context_ = nullptr;
  Owned<VkQueryPool> pool_;
  std::uint32_t count_ = 0;
  std::uint64_t mask_ = 0;
  double period_ = 0.0;
};

}  // namespace facemote::vk
