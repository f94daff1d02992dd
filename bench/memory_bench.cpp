// Memory per frame of reading a clip and of applying one parameter set to it, as peak RSS growth
// over frames. Each measurement runs in a fresh process (this program, re-executed with --child,
// reporting its VmHWM) so that its peak is its own:
//
//   memory/<workload>/Frames[n]   peak RSS of one process doing the workload on an n-frame clip
//   memory/<workload>             bytes_per_frame: (peak at the largest n - peak at the smallest)
//                                 / (largest n - smallest n), the process's fixed cost cancelled
//
// Workloads: read (readFap), apply/cpu and apply/vulkan (readFap, Backend::run with the free
// preset, writeFap: what `facemote apply` does). The clips are synthesizeClip's at --frames
// a,b,... (default 100000,200000,400000), written to a temporary directory first. It reports; it
// never asserts. Exit 0; 1 on an error. The Vulkan workload is reported as skipped when no device
// can be made.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core_cpu/batch.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/synth.h"
#include "host/vulkan_backend.h"

namespace facemote::bench {
namespace {

namespace fs = std::filesystem;

constexpr int kNoDevice = 77;
const char* const kWorkloads[] = {"read", "apply/cpu", "apply/vulkan"};

// The child's work: `workload` on `input`, writing `output` for the apply workloads.
int runChild(const std::string& workload, const std::string& input, const std::string& output) {
  if (workload == "read") {
    const Clip clip = readFap(input);
    return clip.frames > 0 ? 0 : 1;
  }
  std::unique_ptr<Backend> backend;
  try {  // as `facemote apply --backend cpu|vulkan` makes them (the default options)
    if (workload == "apply/cpu") {
      backend = std::make_unique<CpuBackend>();
    } else {
      backend = std::make_unique<vk::VulkanBackend>(vk::VulkanOptions{});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", workload.c_str(), e.what());
    return kNoDevice;
  }
  const Model model{defaultTables(), std::nullopt};
  const std::vector<Clip> clips{readFap(input)};
  const std::vector<Job> jobs{{0, presetByName("free")}};
  backend->run(clips, jobs, model, [&](std::size_t, const Clip& out) { writeFap(out, output); });
  return 0;
}

// The peak RSS of this process since it was exec'd, in bytes (VmHWM belongs to the address space
// exec made, unlike ru_maxrss, which keeps the peak of the process that spawned it).
double peakRss() {
  std::FILE* status = std::fopen("/proc/self/status", "r");
  if (!status) throw std::runtime_error("cannot open /proc/self/status");
  char line[256];
  double kib = -1;
  while (std::fgets(line, sizeof line, status)) {
    if (std::sscanf(line, "VmHWM: %lf kB", &kib) == 1) break;
  }
  std::fclose(status);
  if (kib < 0) throw std::runtime_error("/proc/self/status has no VmHWM");
  return kib * 1024;
}

// Runs this program as a child on one workload; its peak RSS in bytes, nullopt when it had no
// device, throws when it failed.
std::optional<double> measure(const std::string& self, const std::string& workload,
                              const std::string& input, const std::string& output) {
  const std::string command =
      "'" + self + "' --child " + workload + " '" + input + "' '" + output + "'";
  std::FILE* child = ::popen(command.c_str(), "r");
  if (!child) throw std::runtime_error("cannot start " + command);
  double peak = -1;
  const int matched = std::fscanf(child, "peak_rss %lf", &peak);
  const int status = ::pclose(child);
  if (WIFEXITED(status) && WEXITSTATUS(status) == kNoDevice) return std::nullopt;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || matched != 1) {
    throw std::runtime_error(workload + " on " + input + " failed");
  }
  return peak;
}

std::vector<int> parseFrames(const std::string& list) {
  std::vector<int> frames;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) frames.push_back(std::stoi(item));
  if (frames.size() < 2) throw std::runtime_error("--frames needs two sizes or more");
  return frames;
}

// Writes one synthesized clip per size; returns their paths.
std::vector<std::string> writeClips(const fs::path& dir, const std::vector<int>& frames) {
  std::vector<std::string> paths;
  for (int n : frames) {
    SynthOptions options;
    options.frames = n;
    paths.push_back((dir / ("clip-" + std::to_string(n) + ".fap")).string());
    writeFap(synthesizeClip(options), paths.back());
  }
  return paths;
}

void report(const std::string& self, const std::string& workload, const std::vector<int>& frames,
            const std::vector<std::string>& clips, const fs::path& dir) {
  std::vector<double> peaks;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::optional<double> peak =
        measure(self, workload, clips[i], (dir / "out.fap").string());
    if (!peak) {
      std::printf("memory/%-24s skipped: no Vulkan device\n", workload.c_str());
      return;
    }
    peaks.push_back(*peak);
    const std::string name = "memory/" + workload + "/Frames[" + std::to_string(frames[i]) + "]";
    std::printf("%-36s peak_rss %8.1f MiB (%ju bytes of text)\n", name.c_str(), *peak / (1 << 20),
                static_cast<std::uintmax_t>(fs::file_size(clips[i])));
  }
  const double perFrame = (peaks.back() - peaks.front()) / (frames.back() - frames.front());
  std::printf("%-36s bytes_per_frame %6.0f (%d -> %d frames)\n", ("memory/" + workload).c_str(),
              perFrame, frames.front(), frames.back());
}

int run(int argc, char** argv) {
  std::string frameList = "100000,200000,400000";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--child") == 0 && i + 3 < argc) {
      const int rc = runChild(argv[i + 1], argv[i + 2], argv[i + 3]);
      if (rc == 0) std::printf("peak_rss %.0f\n", peakRss());
      return rc;
    }
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      frameList = argv[++i];
      continue;
    }
    std::fprintf(stderr, "usage: %s [--frames N,N,...]\n", argv[0]);
    return 1;
  }
  const std::vector<int> frames = parseFrames(frameList);
  const fs::path dir =
      fs::temp_directory_path() / ("facemote-bench-memory-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  try {
    const std::vector<std::string> clips = writeClips(dir, frames);
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    for (const char* workload : kWorkloads) report(self, workload, frames, clips, dir);
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
  fs::remove_all(dir);
  return 0;
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  try {
    return facemote::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote_bench_memory: %s\n", e.what());
    return 1;
  }
}
