#include "cli/progress.h"

#include <unistd.h>

#include <cmath>

#include "core_cpu/error.h"

namespace facemote::cli {
namespace {

// "1:02:03" or "2:03"; "?" when unknown.
std::string clockText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0 || seconds > 1e8) return "?";
  const auto total = static_cast<long long>(std::llround(seconds));
  char text[32];
  if (total >= 3600) {
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", total / 3600, total / 60 % 60,
                  total % 60);
  } else {
    std::snprintf(text, sizeof text, "%lld:%02lld", total / 60, total % 60);
  }
  return text;
}

}  // namespace

ProgressMode parseProgressMode(std::string_view text) {
  if (text == "auto") return ProgressMode::kAuto;
  if (text == "always") return ProgressMode::kAlways;
  if (text == "never") return ProgressMode::kNever;
  throw InputError("--progress: expected auto, always or never, got '" + std::string(text) + "'");
}

ProgressLine::ProgressLine(ProgressMode mode, std::string label, std::size_t total, std::FILE* out)
    : enabled_(mode == ProgressMode::kAlways ||
               (mode == ProgressMode::kAuto && ::isatty(::fileno(out)) == 1)),
      label_(std::move(label)),
      total_(total),
      out_(out) {}

std::string ProgressLine::text(std::size_t done, double samples, double seconds) const {
  const double rate = seconds > 0 ? samples / seconds : 0;
  const double jobRate = seconds > 0 ? static_cast<double>(done) / seconds : 0;
  const double eta =
      jobRate > 0 ? static_cast<double>(total_ - std::min(done, total_)) / jobRate : NAN;
  char line[160];
  std::snprintf(
      line, sizeof line, "%s: %zu/%zu jobs (%.0f%%), %.3g samples/s, ETA %s", label_.c_str(), done,
      total_, total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0,
      rate, clockText(eta).c_str());
  return line;
}

void ProgressLine::update(std::size_t done, double samples, Clock::time_point now) {
  if (!enabled_ || (drawn_ && now - last_ < kInterval)) return;
  last_ = now;
  drawn_ = true;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  // \r back to the line's start, \033[K clears what a longer line left.
  std::fprintf(out_, "\r%s\033[K", text(done, samples, seconds).c_str());
  std::fflush(out_);
}

void ProgressLine::finish() {
  if (!drawn_) return;
  std::fputs("\r\033[K", out_);
  std::fflush(out_);
  drawn_ = false;
}

}  // namespace facemote::cli
