// The FAP reader's speed: parseFap over texts in memory, beside two baselines over the same bytes
// in the same run.
//
//   read/parse/<text>    parseFap (docs/fap-format.md's checks, the dialects, holdMaskedOut)
//   read/strtod/<text>   the baseline: every whitespace-separated token through strtod, summed,
//                        nothing checked (what a minimal reader of numbers does)
//   read/lines/<text>    the floor: the lines found with memchr, nothing parsed
//
// Texts: synth100k (synthesizeClip's 100,000 frames, the shape of W2's clips, formatFap's
// dialect) and xface (the six shared real clips, each parsed as its own text). bytes_per_second
// is of the text; ns_per_token divides the time by its tokens; vs_strtod is parse's rate over
// strtod's. It reports, never asserts. Options: every --benchmark_* flag.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core_cpu/fap_io.h"
#include "core_cpu/synth.h"

namespace facemote::bench {
namespace {

struct Text {
  std::vector<std::string> files;  // each parsed on its own
  std::size_t bytes = 0;
  std::size_t tokens = 0;
};

std::size_t countTokens(const std::string& s) {
  std::size_t tokens = 0;
  bool inToken = false;
  for (const char c : s) {
    const bool space = c == ' ' || c == '\n' || c == '\t' || c == '\r';
    tokens += (!space && !inToken) ? 1 : 0;
    inToken = !space;
  }
  return tokens;
}

Text textOf(std::vector<std::string> files) {
  Text text{std::move(files)};
  for (const std::string& f : text.files) {
    text.bytes += f.size();
    text.tokens += countTokens(f);
  }
  return text;
}

std::string fileText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

const std::map<std::string, Text>& texts() {
  static const std::map<std::string, Text> all = [] {
    std::map<std::string, Text> t;
    t["synth100k"] = textOf({formatFap(synthesizeClip({.seed = 100, .frames = 100000}))});
    std::vector<std::string> xface;
    for (const auto& entry : std::filesystem::directory_iterator(FACEMOTE_SHARED_DATA "/xface"))
      if (entry.path().extension() == ".fap") xface.push_back(fileText(entry.path()));
    t["xface"] = textOf(std::move(xface));
    return t;
  }();
  return all;
}

// strtod's bytes per second of each text, for parse's vs_strtod.
double& strtodRate(const std::string& name) {
  static std::map<std::string, double> rates;
  return rates[name];
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void report(benchmark::State& state, const Text& text) {
  state.SetBytesProcessed(static_cast<std::int64_t>(text.bytes) * state.iterations());
  state.counters["ns_per_token"] = benchmark::Counter(
      static_cast<double>(text.tokens) * 1e-9 * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void parse(benchmark::State& state, const std::string& name) {
  const Text& text = texts().at(name);
  int frames = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (const std::string& f : text.files) frames += parseFap(f, name).frames;
  }
  const double rate = static_cast<double>(text.bytes * state.iterations()) / secondsSince(start);
  benchmark::DoNotOptimize(frames);
  report(state, text);
  if (strtodRate(name) > 0) state.counters["vs_strtod"] = rate / strtodRate(name);
}

void strtodBaseline(benchmark::State& state, const std::string& name) {
  const Text& text = texts().at(name);
  double sum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (const std::string& f : text.files) {
      const char* p = f.c_str();
      char* end = nullptr;
      for (;;) {
        const double v = std::strtod(p, &end);
        if (end == p) {  // not a number (the header's version and name): skip the token
          while (*p != '\0' && *p != ' ' && *p != '\n') ++p;
          if (*p == '\0') break;
          ++p;
          continue;
        }
        sum += v;
        p = end;
      }
    }
  }
  strtodRate(name) = static_cast<double>(text.bytes * state.iterations()) / secondsSince(start);
  benchmark::DoNotOptimize(sum);
  report(state, text);
}

void linesFloor(benchmark::State& state, const std::string& name) {
  const Text& text = texts().at(name);
  std::size_t lines = 0;
  for (auto _ : state) {
    for (const std::string& f : text.files) {
      const char* p = f.data();
      const char* end = p + f.size();
      while (const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p))) {
        ++lines;
        p = static_cast<const char*>(nl) + 1;
      }
    }
  }
  benchmark::DoNotOptimize(lines);
  report(state, text);
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  using namespace facemote::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  for (const std::string name : {"synth100k", "xface"}) {
    // strtod first, so that parse's vs_strtod has its baseline from the same run.
    benchmark::RegisterBenchmark(("read/strtod/" + name).c_str(), strtodBaseline, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("read/parse/" + name).c_str(), parse, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("read/lines/" + name).c_str(), linesFloor, name)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
