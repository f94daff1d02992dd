// The device's ceilings in one run (bench/ceiling.h): copy bandwidth through vkCmdCopyBuffer and
// through compute shaders of several access shapes, host memcpy beside them, and the peaks of the
// arithmetic the modifier passes spend most on (FMA, pow, sin, exp2).
//
//   facemote_bench_ceiling [--sizes MiB,...] [--repeats N] [--device N] [--validate] [--quick]
//
// Copies: bytes read + written per second, best of N (5) by GPU timestamps, at each size (4, 32
// and 128 MiB by default, capped at one storage binding); each copy is checked bytewise first.
// Arithmetic: operations per second over 1M vec4 items of 64 steps, checked against the host.
// --validate runs with VK_LAYER_KHRONOS_validation and fails (exit 1) on any message; --quick
// (bench.ceiling_smoke) is 1 MiB, 2 repeats and 4,096 items of 16 steps. It reports, never asserts.
// Exit 0; 1 on a wrong result, a validation message or an error.
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "bench/ceiling.h"
#include "host/vk/context.h"
#include "host/vk/validation_log.h"

namespace facemote::bench {
namespace {

struct Options {
  std::vector<std::size_t> sizes{4u << 20, 32u << 20, 128u << 20};
  int repeats = 5;
  std::uint32_t items = 1u << 20;
  std::uint32_t steps = 64;
  bool validate = false;
  std::optional<std::uint32_t> device;
};

Options parseOptions(int& argc, char** argv) {
  Options o;
  if (takeFlag(argc, argv, "--quick")) o = {{1u << 20}, 2, 4096, 16, false, std::nullopt};
  o.validate = takeFlag(argc, argv, "--validate");
  if (auto d = takeValue(argc, argv, "--device"))
    o.device = static_cast<std::uint32_t>(std::stoul(*d));
  if (auto r = takeValue(argc, argv, "--repeats")) o.repeats = std::stoi(*r);
  if (auto s = takeValue(argc, argv, "--sizes")) {
    o.sizes.clear();
    std::stringstream list(*s);
    for (std::string mib; std::getline(list, mib, ',');) o.sizes.push_back(std::stoul(mib) << 20);
  }
  if (argc > 1) throw std::invalid_argument(std::string("unknown argument ") + argv[1]);
  return o;
}

// One row a copy kind, one column a size, in GB/s; memcpy last, for reference.
void printCopies(const vk::Context& context, const Options& o) {
  std::vector<std::vector<Ceiling>> bySize;
  std::printf("%-40s", "copy, GB/s (read + written)");
  for (std::size_t bytes : o.sizes) {
    bytes = std::min(bytes, copyBytesLimit(context));
    std::printf(" %9zu MiB", bytes >> 20);
    bySize.push_back(measureCopies(context, bytes, o.repeats));
  }
  std::printf("\n");
  for (std::size_t row = 0; row < bySize.front().size(); ++row) {
    std::printf("%-40s", bySize.front()[row].name.c_str());
    for (const auto& copies : bySize) std::printf(" %13.2f", copies[row].rate * 1e-9);
    std::printf("\n");
  }
  std::printf("%-40s", "memcpy (host, one thread)");
  for (std::size_t bytes : o.sizes)
    std::printf(" %13.2f", memcpyRate(std::min(bytes, copyBytesLimit(context)), o.repeats) * 1e-9);
  std::printf("\n%-40s", "best shader copy / vkCmdCopyBuffer");
  for (const auto& copies : bySize)
    std::printf(" %13.2f", bestShaderCopy(copies).rate / copyBufferRate(copies).rate);
  std::printf("\n");
}

void printArithmetic(const vk::Context& context, const Options& o) {
  std::printf("arithmetic, G operations/s (%u vec4 items x %u steps, 2 chains)\n", o.items,
              o.steps);
  for (const Ceiling& c : measureArithmetic(context, o.items, o.steps, o.repeats))
    std::printf("%-40s %13.2f\n", c.name.c_str(), c.rate * 1e-9);
}

// Runs everything; false when validation recorded a message.
bool run(const Options& o) {
  std::shared_ptr<vk::ValidationLog> log;
  {
    const vk::Context context(vk::ContextOptions{o.validate, o.device, {}});
    log = context.validationLog();
    const vk::DeviceInfo& info = context.info();
    std::printf("device [%u] %s, driver %s %s; best of %d; %s\n", info.index, info.name.c_str(),
                info.driverName.c_str(), info.driverInfo.c_str(), o.repeats, loadAverage().c_str());
    printCopies(context, o);
    printArithmetic(context, o);
    std::printf("%s (after)\n", loadAverage().c_str());
  }
  if (!log || log->count() == 0) return true;
  for (const std::string& m : log->messages()) std::fprintf(stderr, "validation: %s\n", m.c_str());
  return false;
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  try {
    return facemote::bench::run(facemote::bench::parseOptions(argc, argv)) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote_bench_ceiling: %s\n", e.what());
    return 1;
  }
}
