// Where the time of `facemote preview ... -o clip.mp4` goes: three inputs side by side, 256 x 256
// each, a 10 s clip at 25 fps (250 frames), drawing with cairo in this process against encoding
// with the ffmpeg program, all in one run:
//
//   preview/draw/Inputs[3]/Frames[250]/Size[256]   the baseline: every frame drawn, none encoded
//   preview/mp4/Inputs[3]/Frames[250]/Size[256]    writeVideo: drawn, piped to ffmpeg, written
//
// The mp4 arm's counters split its wall time: drawing_s (cairo), blocked_s (waiting for ffmpeg to
// take frames from the pipe), finishing_s (waiting for ffmpeg after the last frame), and
// ffmpeg_cpu_s (ffmpeg's own user + system time, on other cores while this process draws);
// vs_draw is its time over the draw arm's. The inputs are a synthesized clip and its
// indirect-sustained and free variants (CPU reference).
//
// Before timing, one video is written and ffprobe must count 250 frames of 768 x 336 at 25/1
// fps; a mismatch exits 1. --quick: 25 frames, one iteration each (a smoke run, for CI); plus
// every --benchmark_* flag.
#include <benchmark/benchmark.h>

#include <cairo.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "core_cpu/modifier.h"
#include "core_cpu/synth.h"
#include "core_cpu/tables.h"
#include "plot/cairo_output.h"
#include "preview/video.h"

namespace facemote::bench {
namespace {

using namespace facemote::preview;
constexpr int kSize = 256;

std::vector<PreviewRow> inputs(int frames) {
  const Clip clip = synthesizeClip({1, frames, 25.0, true});
  const Model model{defaultTables(), std::nullopt};
  return {{"synth", {}, clip},
          {"indirect-sustained", {}, modifyClip(clip, presetByName("indirect-sustained"), model)},
          {"free", {}, modifyClip(clip, presetByName("free"), model)}};
}

std::string benchName(const char* arm, const std::vector<PreviewRow>& rows) {
  return std::string("preview/") + arm + "/Inputs[" + std::to_string(rows.size()) + "]/Frames[" +
         std::to_string(rows[0].clip.frames) + "]/Size[" + std::to_string(kSize) + "]";
}

// Draws every frame into one surface, as writeVideo does, without encoding.
double drawAll(const std::vector<PreviewRow>& rows) {
  const VideoLayout layout = videoLayout(static_cast<int>(rows.size()), kSize);
  const VideoTiming timing = videoTiming(rows);
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height),
                     cairo_surface_destroy);
  double checksum = 0;
  for (int f = 0; f < timing.frames; ++f) {
    CairoPtr cr(cairo_create(surface.get()), cairo_destroy);
    drawVideoFrame(cr.get(), layout, defaultFaceModel(), rows, timing, f);
    cairo_surface_flush(surface.get());
    checksum += cairo_image_surface_get_data(surface.get())[0];
  }
  return checksum;
}

std::string probe(const std::string& path) {
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -of csv=p=0 -show_entries "
      "stream=width,height,r_frame_rate,nb_read_frames '" +
      path + "'";
  std::string out;
  if (std::FILE* p = ::popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
    ::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

bool checkOnce(const std::vector<PreviewRow>& rows, const std::string& path) {
  writeVideo(path, defaultFaceModel(), rows, kSize);
  const VideoLayout layout = videoLayout(static_cast<int>(rows.size()), kSize);
  const std::string expected = std::to_string(layout.width) + "," + std::to_string(layout.height) +
                               ",25/1," + std::to_string(rows[0].clip.frames);
  const std::string found = probe(path);
  if (found != expected) {
    std::fprintf(stderr, "%s: ffprobe reads %s, expected %s\n", path.c_str(), found.c_str(),
                 expected.c_str());
  }
  return found == expected;
}

std::map<std::string, double>& drawSeconds() {
  static std::map<std::string, double> seconds;
  return seconds;
}

void registerArms(const std::vector<PreviewRow>& rows, const std::string& path, bool quick) {
  const std::string draw = benchName("draw", rows);
  auto* a = benchmark::RegisterBenchmark(draw.c_str(), [&rows, draw](benchmark::State& state) {
    const auto start = std::chrono::steady_clock::now();
    for (auto _ : state) benchmark::DoNotOptimize(drawAll(rows));
    drawSeconds()[draw] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
        static_cast<double>(state.iterations());
    state.counters["frames_per_second"] =
        benchmark::Counter(rows[0].clip.frames, benchmark::Counter::kIsIterationInvariantRate);
  });
  auto* b = benchmark::RegisterBenchmark(
      benchName("mp4", rows).c_str(), [&rows, path, draw](benchmark::State& state) {
        VideoStats total;
        for (auto _ : state) {
          const VideoStats s = writeVideo(path, defaultFaceModel(), rows, kSize);
          total.drawing += s.drawing;
          total.encoder.blocked += s.encoder.blocked;
          total.encoder.finishing += s.encoder.finishing;
          total.encoder.encoderCpu += s.encoder.encoderCpu;
          total.total += s.total;
        }
        const double n = static_cast<double>(state.iterations());
        state.counters["drawing_s"] = total.drawing / n;
        state.counters["blocked_s"] = total.encoder.blocked / n;
        state.counters["finishing_s"] = total.encoder.finishing / n;
        state.counters["ffmpeg_cpu_s"] = total.encoder.encoderCpu / n;
        state.counters["frames_per_second"] =
            benchmark::Counter(rows[0].clip.frames, benchmark::Counter::kIsIterationInvariantRate);
        if (drawSeconds().count(draw))
          state.counters["vs_draw"] = total.total / n / drawSeconds()[draw];
      });
  for (auto* arm : {a, b}) {
    arm->Unit(benchmark::kMillisecond)->UseRealTime();
    if (quick) arm->Iterations(1);
  }
}

bool takeFlag(int& argc, char** argv, const char* flag) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], flag) == 0) {
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      return true;
    }
  }
  return false;
}

}  // namespace
}  // namespace facemote::bench

int main(int argc, char** argv) {
  using namespace facemote::bench;
  try {
    const bool quick = takeFlag(argc, argv, "--quick");
    benchmark::Initialize(&argc, argv);
    const std::vector<facemote::preview::PreviewRow> rows = inputs(quick ? 25 : 250);
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("facemote-bench-preview-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "clip.mp4").string();
    const bool ok = checkOnce(rows, path);
    if (ok) {
      registerArms(rows, path, quick);
      benchmark::RunSpecifiedBenchmarks();
    }
    std::filesystem::remove_all(dir);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote_bench_preview: %s\n", e.what());
    return 1;
  }
}
