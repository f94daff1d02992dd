#include "preview/preview_rows.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core_cpu/error.h"
#include "core_cpu/text_format.h"
#include "preview/fap_motion.h"

namespace facemote::preview {
std::string secondsText(double t) {
  char text[40];
  std::snprintf(text, sizeof text, "%.3f", t);
  std::string s = text;
  while (s.back() == '0') s.pop_back();  // "1.200" -> "1.2", "0.000" -> "0"
  if (s.back() == '.') s.pop_back();
  return s + " s";
}

namespace {

// A time at most `last` (with a millisecond's slack, for "--every 0.04" on 25 fps clips).
void checkTime(double t, double last, const std::string& option, const std::string& text) {
  if (!std::isfinite(t) || t < 0) {
    throw InputError(option + ": '" + text + "' is not a time in seconds >= 0");
  }
  if (t > last + 1e-3) {
    throw InputError(option + ": " + secondsText(t) + " is after the last frame of every input (" +
                     secondsText(last) + ")");
  }
}

}  // namespace

void checkRows(const std::vector<PreviewRow>& rows) {
  if (rows.empty() || rows.size() > kMaxRows) {
    throw InputError("preview: expected 1 to 32 inputs, found " + std::to_string(rows.size()));
  }
  for (const PreviewRow& r : rows) {
    if (r.clip.frames < 1) throw InputError(r.label, 0, "has no frames to draw");
  }
}

int frameAt(const Clip& clip, double seconds) {
  const double f = std::floor(seconds * clip.fps + 1e-9);
  if (!(f > 0)) return 0;
  return f >= clip.frames - 1 ? clip.frames - 1 : static_cast<int>(f);
}

double lastFrameTime(const std::vector<PreviewRow>& rows) {
  double last = 0;
  for (const PreviewRow& r : rows) last = std::max(last, (r.clip.frames - 1) / r.clip.fps);
  return last;
}

std::vector<std::string> effortLines(const Effort& e) {
  return {"space " + numberText(e.space) + "  weight " + numberText(e.weight),
          "time " + numberText(e.time) + "  flow " + numberText(e.flow)};
}

std::vector<int> undrawnFaps(const std::vector<PreviewRow>& rows) {
  std::vector<int> out;
  for (const FapMotion& m : fapMotions()) {
    if (m.kind != MotionKind::kUnsupported) continue;
    const bool used = std::any_of(rows.begin(), rows.end(), [&](const PreviewRow& r) {
      for (int f = 0; f < r.clip.frames; ++f)
        if (r.clip.masked(f, m.fap)) return true;
      return false;
    });
    if (used) out.push_back(m.fap);
  }
  return out;
}

std::string undrawnMessage(const std::vector<int>& faps) {
  std::string text = "not drawn:";
  for (std::size_t i = 0; i < faps.size(); ++i) {
    text += (i ? ", FAP " : " FAP ") + std::to_string(faps[i]) + " " +
            std::string(fapInfo(faps[i]).name);
  }
  return text + " (the preview draws no visemes, expressions or tongue)";
}

std::vector<double> everyTimes(double every, double last) {
  if (!std::isfinite(every) || every <= 0) {
    throw InputError("--every: expected seconds > 0, found " + numberText(every));
  }
  const double columns = std::floor(last / every + 1e-9) + 1;
  if (columns > kMaxColumns) {
    throw InputError("--every " + numberText(every) + " gives " + numberText(columns) +
                     " columns over " + secondsText(last) + "; at most 64: choose a longer step");
  }
  std::vector<double> times;
  for (int i = 0; i < static_cast<int>(columns); ++i) times.push_back(i * every);
  return times;
}

std::vector<double> listedTimes(const std::string& list, double last) {
  std::vector<double> times;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    double t = NAN;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), t);
    if (ec != std::errc() || end != item.data() + item.size()) t = NAN;
    checkTime(t, last, "--at", item);
    times.push_back(t);
    if (times.size() > kMaxColumns) throw InputError("--at: at most 64 times");
    start = comma + 1;
  }
  return times;
}

std::vector<double> defaultTimes(double last) {
  if (last <= 0) return {0.0};
  std::vector<double> times;  // in hundredths of a second, so the time codes read simply
  for (int i = 0; i < 6; ++i) times.push_back(std::floor(last * i / 5 * 100 + 1e-6) / 100);
  return times;
}

}  // namespace facemote::preview
