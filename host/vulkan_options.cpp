#include "host/vulkan_options.h"

#include <charconv>
#include <numeric>
#include <string>

#include "core_cpu/error.h"

namespace facemote::vk {

const char* layoutName(DataLayout layout) {
  switch (layout) {
    case DataLayout::kChannel:
      return "channel";
    case DataLayout::kInterleaved:
      return "interleaved";
    default:
      return "auto";
  }
}

std::optional<DataLayout> layoutFromName(std::string_view name) {
  for (DataLayout l : {DataLayout::kAuto, DataLayout::kChannel, DataLayout::kInterleaved}) {
    if (name == layoutName(l)) return l;
  }
  return std::nullopt;
}

const char* passName(int pass) {
  static constexpr const char* kNames[kPassKinds] = {"fused", "modulate", "analyze", "free",
                                                     "quick", "sustain",  "clamp"};
  return pass >= 0 && pass < kPassKinds ? kNames[pass] : "?";
}

double StageProfile::gpuTotalNs() const {
  return std::accumulate(gpuNs.begin(), gpuNs.end(), 0.0);
}

namespace {

// The number after "name:", at least 1.
std::uint64_t positiveNumber(std::string_view item, std::string_view value) {
  std::uint64_t n = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc() || end != value.data() + value.size() || n == 0) {
    throw InputError("fault injection '" + std::string(item) + "': '" + std::string(value) +
                     "' is not a whole number of at least 1");
  }
  return n;
}

std::uint32_t count(std::string_view item, std::string_view value) {
  const std::uint64_t n = positiveNumber(item, value);
  if (n > UINT32_MAX) {
    throw InputError("fault injection '" + std::string(item) + "': the count is too large");
  }
  return static_cast<std::uint32_t>(n);
}

void parseItem(std::string_view item, FaultInjection& faults) {
  const std::size_t colon = item.find(':');
  const std::string_view name = item.substr(0, colon);
  const std::string_view value = colon == std::string_view::npos ? "" : item.substr(colon + 1);
  if (name == "allocations-fail-from") {
    faults.failAllocationsFromBytes = positiveNumber(item, value);
  } else if (name == "device-lost-at-submission") {
    faults.loseDeviceAtSubmission = count(item, value);
  } else if (name == "pipelines-fail-from") {
    faults.failPipelinesFrom = count(item, value);
  } else {
    throw InputError("fault injection '" + std::string(item) +
                     "': expected allocations-fail-from:BYTES, device-lost-at-submission:N or "
                     "pipelines-fail-from:N");
  }
}

}  // namespace

FaultInjection parseFaultInjection(std::string_view text) {
  FaultInjection faults;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    parseItem(text.substr(0, comma), faults);
    text = comma == std::string_view::npos ? "" : text.substr(comma + 1);
  }
  return faults;
}

}  // namespace facemote::vk
