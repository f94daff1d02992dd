#pragma once
// Where a run's time goes before and after its jobs: with FACEMOTE_TRACE=1 in the environment,
// tracePhase prints "facemote: trace: T ms: PHASE" on stderr, T the milliseconds since the first
// call (docs/performance.md, "Per-clip preparation, the reader and the unpack"). Without it, one
// test of a flag read once.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace facemote {

inline void tracePhase(const char* phase) {
  static const bool on = [] {
    const char* value = std::getenv("FACEMOTE_TRACE");
    return value != nullptr && std::strcmp(value, "1") == 0;
  }();
  if (!on) return;
  static const auto start = std::chrono::steady_clock::now();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "facemote: trace: %.1f ms: %s\n", ms, phase);
}

}  // namespace facemote
