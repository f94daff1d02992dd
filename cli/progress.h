#pragma once
// One progress line on stderr for long runs: jobs done of total, samples/s, ETA, redrawn in
// place at most 10 times a second, and erased when the run ends so the summary line stands
// alone (docs/sweep.md, "Progress"). Never written to the outputs.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace facemote::cli {

enum class ProgressMode { kAuto, kAlways, kNever };

// "auto" (only when stderr is a terminal), "always" or "never"; throws InputError otherwise.
ProgressMode parseProgressMode(std::string_view text);

class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;
  // `label` starts the line ("sweep"); `total` is the jobs this run runs. Draws on `out` when
  // mode is kAlways, or kAuto and `out` is a terminal.
  ProgressLine(ProgressMode mode, std::string label, std::size_t total, std::FILE* out = stderr);
  // Counts since the start; redraws when 100 ms have passed since the last draw (`now` is for
  // tests).
  void update(std::size_t done, double samples, Clock::time_point now = Clock::now());
  // Erases the line, if one was drawn.
  void finish();
  bool enabled() const { return enabled_; }
  // The text of the line for these counts after `seconds` ("sweep: 120/1440 jobs (8%), 1.2e+06
  // samples/s, ETA 0:11").
  std::string text(std::size_t done, double samples, double seconds) const;

 private:
  static constexpr std::chrono::milliseconds kInterval{100};
  bool enabled_;
  std::string label_;
  std::size_t total_;
  std::FILE* out_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_{};
  bool drawn_ = false;
};

}  // namespace facemote::cli
