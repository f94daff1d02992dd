#pragma once
// What the benchmarks share: their command-line flags, the seeded parameter sets of their
// workloads, and the comparison of an output with the CPU reference's.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core_cpu/clip.h"
#include "core_cpu/effort.h"

namespace facemote::bench {

// Whether `flag` is in argv; removes it.
bool takeFlag(int& argc, char** argv, const char* flag);
// The value after `flag`, removed from argv with it; empty when absent.
std::optional<std::string> takeValue(int& argc, char** argv, const char* flag);

// `count` sets: the presets, full Sustained, full Quick, then seeded mixed values (each
// parameter 0 a fifth of the time, at a pole a tenth, else uniform in [-1, 1]).
std::vector<Effort> parameterSets(std::size_t count, std::uint64_t seed);

// The FAPs the Effort modifiers act on (51 of 68): the samples of a frame.
int affectedFaps();

// The largest rounded difference between `actual` and `expected` over affected FAPs; prints the
// first value off by more than one count (`job` names it).
double worstCountError(const Clip& expected, const Clip& actual, std::size_t job);

}  // namespace facemote::bench
