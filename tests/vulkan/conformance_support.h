#pragma once
// The conformance tests' measure: the per (job, channel) tolerances of core_cpu/conformance.h
// (docs/conformance.md, shared with `facemote conform`), and the error statistics a batch
// reports. Header-only because tests/CMakeLists.txt builds exactly tests/vulkan/*_test.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "core_cpu/clip.h"
#include "core_cpu/conformance.h"
#include "core_cpu/effort.h"
#include "core_cpu/fap_table.h"
#include "core_cpu/modifier.h"
#include "host/modifier_model.h"

namespace facemote::vk::test {

// Errors of a batch against the reference, and the worst sample.
struct ErrorStats {
  double maxAbs = 0, maxRel = 0, sumAbs = 0, maxRatio = 0;  // ratio: error / tolerance
  std::uint64_t samples = 0, failures = 0, integerDiffs = 0, integerDiffsOver1 = 0;
  std::uint64_t integerDiffsNearHalf = 0;  // the reference within 1e-3 of a half-integer
  std::string worst, firstFailure;

  void add(const ErrorStats& o) {
    maxAbs = std::max(maxAbs, o.maxAbs);
    maxRel = std::max(maxRel, o.maxRel);
    sumAbs += o.sumAbs;
    samples += o.samples;
    failures += o.failures;
    integerDiffs += o.integerDiffs;
    integerDiffsOver1 += o.integerDiffsOver1;
    integerDiffsNearHalf += o.integerDiffsNearHalf;
    if (o.maxRatio > maxRatio) worst = o.worst;
    maxRatio = std::max(maxRatio, o.maxRatio);
    if (firstFailure.empty()) firstFailure = o.firstFailure;
  }
  std::string summary() const {
    std::ostringstream s;
    s << samples << " samples: max abs " << maxAbs << ", mean abs "
      << (samples ? sumAbs / samples : 0) << ", max rel (|ref| >= 1) " << maxRel
      << ", max error/tolerance " << maxRatio << ", written integers differing " << integerDiffs
      << " (near a half: " << integerDiffsNearHalf << ", by more than 1: " << integerDiffsOver1
      << "); worst: " << worst;
    return s.str();
  }
};

// Compares every affected channel of `gpu` with `ref` (outputs of job `name` on `input`).
inline ErrorStats compareClips(const std::string& name, const Clip& input, const Effort& effort,
                               const Model& model, const Clip& ref, const Clip& gpu) {
  ErrorStats st;
  for (int fap : channelFaps()) {
    const ChannelTolerance tol = channelTolerance(input, fap, effort, model);
    for (int f = 0; f < input.frames; ++f) {
      const double e = ref.value(f, fap), a = gpu.value(f, fap);
      const double abs = std::abs(a - e), bound = tol.atol + tol.rtol * std::abs(e);
      const long long di =
          std::llabs(writtenInteger(ref.value(f, fap)) - writtenInteger(gpu.value(f, fap)));
      st.integerDiffs += di != 0;
      st.integerDiffsOver1 += di > 1;
      const double frac = std::abs(e) - std::floor(std::abs(e));
      st.integerDiffsNearHalf += di != 0 && std::abs(frac - 0.5) < 1e-3;
      st.maxAbs = std::max(st.maxAbs, abs);
      if (std::abs(e) >= 1) st.maxRel = std::max(st.maxRel, abs / std::abs(e));  // >= 1 unit
      st.sumAbs += abs;
      ++st.samples;
      const auto where = [&] {
        std::ostringstream w;
        w << name << ", " << fapInfo(fap).name << ", frame " << f << ": expected " << e
          << ", actual " << a << ", |diff| " << abs << ", tolerance " << bound;
        return w.str();
      };
      const double ratio = bound > 0 ? abs / bound : (abs > 0 ? INFINITY : 0);
      if (ratio > st.maxRatio) {
        st.maxRatio = ratio;
        st.worst = where();
      }
      if ((abs > bound || di > 1) && st.failures++ == 0) st.firstFailure = where();
    }
  }
  return st;
}

}  // namespace facemote::vk::test
