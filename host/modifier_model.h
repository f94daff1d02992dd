#pragma once
// The host side of shaders/modifier_layout.h: the device channels, the model as the shaders read
// it, and the per-job constants the host computes in double.
#include <array>

#include "core_cpu/effort.h"
#include "core_cpu/modifier.h"
#include "shaders/modifier_layout.h"

namespace facemote::vk {

// Device channel c is FAP channelFaps()[c]: the 51 affected FAPs in FAP-number order.
const std::array<int, gpu::kChannels>& channelFaps();

// The model in float: each channel's slopes and offsets (channelSlopes, channelOffsets),
// regions from freeRegion, phases in cycles, and with ranges the caricature bounds
// [min(k*lo, lo), max(k*hi, hi)] (caricatureBounds) per channel.
gpu::ModelTables packModel(const Model& model);

// The job-level fields of a JobDesc for `effort` on a clip at `fps`: the parameters, Step A's
// radius, Step T's Sustained passes per level (computed in double as the reference does), the
// Free sine's split phase constants, and its route (routeJob). Buffer bases, strides, frames and
// channels are left 0.
gpu::JobDesc describeJob(const Effort& effort, double fps, const Constants& constants);

}  // namespace facemote::vk
