#include "host/vk/timestamp.h"

#include <stdexcept>

#include "host/vk/vk_check.h"
#include "host/vk/vk_struct.h"

namespace facemote::vk {

TimestampPool::TimestampPool(const Context& context, std::uint32_t count)
    : context_(&context),
      pool_(context.device(), vkDestroyQueryPool),
      count_(count),
      period_(context.info().timestampPeriod) {
  const std::uint32_t bits = context.info().timestampValidBits;
  if (bits == 0) {
    throw DeviceError("the compute queue of " + context.info().name + " has no timestamps");
  }
  mask_ = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  auto info = vkStruct<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = count;
  VK_CHECK(vkCreateQueryPool(context.device(), &info, nullptr, pool_.out()));
}

std::vector<std::uint64_t> TimestampPool::ticks() const {
  std::vector<std::uint64_t> values(count_);
  VK_CHECK(vkGetQueryPoolResults(
      context_->device(), pool_.get(), 0, count_, values.size() * sizeof(std::uint64_t),
      values.data(), sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  for (std::uint64_t& v : values) {
    v &= mask_;
  }
  return values;
}

double TimestampPool::elapsedNs(std::uint64_t begin, std::uint64_t end) const {
  return static_cast<double>((end - begin) & mask_) * period_;
}

double TimestampPool::elapsedNs(std::uint32_t first, std::uint32_t last) const {
  if (first >= count_ || last >= count_) {
    throw std::out_of_range("TimestampPool::elapsedNs: mark outside the pool");
  }
  const std::vector<std::uint64_t> t = ticks();
  return elapsedNs(t[first], t[last]);
}

}  // namespace facemote::vk
