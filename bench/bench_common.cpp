#include "bench/bench_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "core_cpu/fap_table.h"

namespace facemote::bench {
namespace {

double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1p-53;
}

// A mix: a fifth of values 0, a tenth at a pole, the rest uniform in [-1, 1].
float mixedValue(std::mt19937_64& rng) {
  const double pick = unit(rng);
  if (pick < 0.2) return 0.0f;
  if (pick < 0.3) return unit(rng) < 0.5 ? -1.0f : 1.0f;
  return static_cast<float>(2.0 * unit(rng) - 1.0);
}

}  // namespace

bool takeFlag(int& argc, char** argv, const char* flag) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], flag) == 0) {
      std::copy(argv + i + 1, argv + argc, argv + i);
      --argc;
      return true;
    }
  }
  return false;
}

std::optional<std::string> takeValue(int& argc, char** argv, const char* flag) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], flag) == 0) {
      std::string value = argv[i + 1];
      std::copy(argv + i + 2, argv + argc, argv + i);
      argc -= 2;
      return value;
    }
  }
  return std::nullopt;
}

std::vector<Effort> parameterSets(std::size_t count, std::uint64_t seed) {
  std::vector<Effort> sets;
  for (const Preset& p : presets()) sets.push_back(p.effort);
  sets.push_back({0, 0, -1, 0});
  sets.push_back({0, 0, 1, 0});
  std::mt19937_64 rng(seed);
  while (sets.size() < count) {
    sets.push_back({mixedValue(rng), mixedValue(rng), mixedValue(rng), mixedValue(rng)});
  }
  sets.resize(count);
  return sets;
}

int affectedFaps() {
  const auto& table = fapTable();
  return static_cast<int>(
      std::count_if(table.begin(), table.end(), [](const FapInfo& f) { return f.affected; }));
}

double worstCountError(const Clip& expected, const Clip& actual, std::size_t job) {
  double worst = 0;
  for (int f = 0; f < expected.frames; ++f) {
    for (const FapInfo& fap : fapTable()) {
      if (!fap.affected) continue;
      const double want = std::round(expected.value(f, fap.number));
      const double got = std::round(actual.value(f, fap.number));
      if (std::abs(got - want) > 1 && worst <= 1) {
        std::fprintf(stderr, "job %zu, FAP %d, frame %d: expected %.0f, got %.0f\n", job,
                     fap.number, f, want, got);
      }
      worst = std::max(worst, std::abs(got - want));
    }
  }
  return worst;
}

}  // namespace facemote::bench
