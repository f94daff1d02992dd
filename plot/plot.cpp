#include "plot/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/text_format.h"
#include "plot/cairo_output.h"
#include "plot/envelope.h"

namespace facemote {
namespace {

// Page geometry in pixels (SVG points): panels stacked under a title and legend.
constexpr int kWidth = 960;
constexpr double kLeft = 96;  // room for tick labels and the rotated y label
constexpr double kRight = 24;
constexpr double kTitleHeight = 40;
constexpr double kLegendRowHeight = 22;
constexpr double kPanelHeight = 190;
constexpr double kPanelGap = 18;
constexpr double kBottom = 52;  // tick labels and "time [s]" under the last panel
constexpr double kFontSize = 12;

// Tableau 10: distinct, colour-blind-friendly hues.
constexpr double kColours[][3] = {
    {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
    {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
    {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};
constexpr int kColourCount = sizeof kColours / sizeof kColours[0];

struct Range {
  double lo, hi;
};
struct Rect {
  double x, y, w, h;
};

PageFormat formatFor(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".svg") return PageFormat::kSvg;
  if (ext == ".png") return PageFormat::kPng;
  throw InputError(path, 0, "unknown plot format '" + ext + "'; use .svg or .png");
}

// A step of 1, 2 or 5 x 10^k giving about `target` intervals over `span`.
double niceStep(double span, int target) {
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return magnitude * (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0);
}

std::vector<double> ticks(const Range& r, int target) {
  const double step = niceStep(r.hi - r.lo, target);
  std::vector<double> out;
  for (double t = std::ceil(r.lo / step - 1e-9) * step; t <= r.hi + step * 1e-9; t += step) {
    out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);  // no "-0" or "1e-13" labels
  }
  return out;
}

std::string tickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Masked-in values of `fap` over all series, padded 8% so curves clear the frame; a flat or empty
// channel gets a symmetric range around its value.
Range valueRange(const std::vector<PlotSeries>& series, int fap) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const PlotSeries& s : series) {
    for (int f = 0; f < s.clip->frames; ++f) {
      if (!s.clip->masked(f, fap)) continue;
      lo = std::min(lo, static_cast<double>(s.clip->value(f, fap)));
      hi = std::max(hi, static_cast<double>(s.clip->value(f, fap)));
    }
  }
  if (lo > hi) return {-1.0, 1.0};
  if (hi - lo < 1e-6) {
    const double half = std::max(1.0, std::abs(lo) * 0.1);
    return {lo - half, hi + half};
  }
  const double pad = 0.08 * (hi - lo);
  return {lo - pad, hi + pad};
}

Range timeRange(const std::vector<PlotSeries>& series) {
  double end = 0.0;
  for (const PlotSeries& s : series) end = std::max(end, (s.clip->frames - 1) / s.clip->fps);
  return {0.0, end > 0.0 ? end : 1.0};
}

double mapX(const Rect& r, const Range& x, double t) {
  return r.x + (t - x.lo) / (x.hi - x.lo) * r.w;
}
double mapY(const Rect& r, const Range& y, double v) {
  return r.y + r.h - (v - y.lo) / (y.hi - y.lo) * r.h;
}

void setColour(cairo_t* cr, int index) {
  const double* c = kColours[index % kColourCount];
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
}

// The band's fill: the first colour, light.
void setBandColour(cairo_t* cr) {
  const double* c = kColours[0];
  cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.28);
}

// One legend entry: a line swatch in colour `colour`, or the band's filled swatch.
struct LegendEntry {
  std::string label;
  int colour;
  bool band;
};

std::vector<LegendEntry> legendEntries(const std::vector<PlotSeries>& series, PlotStyle style) {
  if (style == PlotStyle::kEnvelope) {
    return {{"min-max of " + countText(series.size(), "clip"), 0, true}, {"mean", 0, false}};
  }
  std::vector<LegendEntry> entries;
  for (size_t i = 0; i < series.size(); ++i)
    entries.push_back({series[i].label, static_cast<int>(i), false});
  return entries;
}

void drawSwatch(cairo_t* cr, const LegendEntry& entry, double x, double y, double swatch) {
  if (entry.band) {
    setBandColour(cr);
    cairo_rectangle(cr, x, y - 6, swatch, 12);
    cairo_fill(cr);
    return;
  }
  setColour(cr, entry.colour);
  cairo_set_line_width(cr, 2.5);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + swatch, y);
  cairo_stroke(cr);
}

// Legend entries flow left to right and wrap; returns the number of rows. Draws when `draw`.
int layoutLegend(cairo_t* cr, const std::vector<LegendEntry>& entries, double top, bool draw) {
  const double swatch = 24, pad = 8, spacing = 24;
  double x = kLeft;
  int row = 0;
  for (const LegendEntry& entry : entries) {
    const double w = swatch + pad + textWidth(cr, entry.label);
    if (x > kLeft && x + w > kWidth - kRight) {
      x = kLeft;
      ++row;
    }
    if (draw) {
      const double y = top + row * kLegendRowHeight + kLegendRowHeight / 2;
      drawSwatch(cr, entry, x, y, swatch);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      drawText(cr, entry.label, x + swatch + pad, y, 0.0, 0.5);
    }
    x += w + spacing;
  }
  return row + 1;
}

// Legend rows need text measurement, so they are counted on a scratch surface before the page
// size is fixed.
int legendRows(const std::vector<LegendEntry>& entries) {
  SurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1), cairo_surface_destroy);
  CairoPtr cr(cairo_create(scratch.get()), cairo_destroy);
  setFont(cr.get(), kFontSize, false);
  return layoutLegend(cr.get(), entries, 0.0, false);
}

// Horizontal grid and y tick labels; vertical grid at the time ticks, labelled on the last panel.
void drawAxes(cairo_t* cr, const Rect& r, const Range& x, const Range& y, bool timeLabels) {
  cairo_set_line_width(cr, 1.0);
  for (double v : ticks(y, 5)) {
    const double py = std::round(mapY(r, y, v)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, r.x, py);
    cairo_line_to(cr, r.x + r.w, py);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    drawText(cr, tickLabel(v), r.x - 6, py, 1.0, 0.5);
  }
  for (double t : ticks(x, 10)) {
    const double px = std::round(mapX(r, x, t)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, px, r.y);
    cairo_line_to(cr, px, r.y + r.h + (timeLabels ? 4 : 0));
    cairo_stroke(cr);
    if (!timeLabels) continue;
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    drawText(cr, tickLabel(t), px, r.y + r.h + 7, 0.5, 0.0);
  }
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_rectangle(cr, std::round(r.x) + 0.5, std::round(r.y) + 0.5, std::round(r.w),
                  std::round(r.h));
  cairo_stroke(cr);
}

// Rotated "name [UNIT]" centred on the panel's left edge, left of the tick labels.
void drawYLabel(cairo_t* cr, const Rect& r, int fap) {
  const FapInfo& info = fapInfo(fap);
  const std::string label = std::string(info.name) + " [" + std::string(unitName(info.unit)) + "]";
  cairo_save(cr);
  cairo_translate(cr, 16, r.y + r.h / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  drawText(cr, label, 0, 0, 0.5, 0.0);
  cairo_restore(cr);
}

// One clip's curve, broken where the FAP is masked out; an isolated masked-in frame is a dot.
void drawCurve(cairo_t* cr, const Rect& r, const Range& x, const Range& y, const Clip& clip,
               int fap) {
  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.w, r.h);
  cairo_clip(cr);
  cairo_set_line_width(cr, 1.8);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int f = 0; f < clip.frames; ++f) {
    if (!clip.masked(f, fap)) continue;
    const double px = mapX(r, x, f / clip.fps), py = mapY(r, y, clip.value(f, fap));
    const bool joined = f > 0 && clip.masked(f - 1, fap);
    const bool continues = f + 1 < clip.frames && clip.masked(f + 1, fap);
    if (!joined && !continues) {
      cairo_arc(cr, px, py, 2.2, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    } else if (joined) {
      cairo_line_to(cr, px, py);
    } else {
      cairo_move_to(cr, px, py);
    }
    if (joined && !continues) cairo_stroke(cr);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

// The band (min to max) and the mean line of every clip, bin by bin; a bin without values breaks
// both.
void drawEnvelope(cairo_t* cr, const Rect& r, const Range& x, const Range& y,
                  const std::vector<PlotSeries>& series, int fap) {
  std::vector<const Clip*> clips;
  for (const PlotSeries& s : series) clips.push_back(s.clip);
  const std::vector<EnvelopeBin> bins = envelopeBins(clips, fap, x.hi, 2 * kWidth);
  const double width = x.hi / static_cast<double>(bins.size());
  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.w, r.h);
  cairo_clip(cr);
  setBandColour(cr);
  for (const EnvelopeBin& b : bins) {
    if (b.count == 0) continue;
    const double x0 = mapX(r, x, b.start), x1 = mapX(r, x, b.start + width);
    const double top = mapY(r, y, b.hi), bottom = mapY(r, y, b.lo);
    cairo_rectangle(cr, x0, top - 0.5, x1 - x0, bottom - top + 1.0);  // a flat bin stays visible
  }
  cairo_fill(cr);
  setColour(cr, 0);
  cairo_set_line_width(cr, 1.5);
  bool open = false;
  for (const EnvelopeBin& b : bins) {
    if (b.count == 0) {
      open = false;
      continue;
    }
    const double px = mapX(r, x, b.start + width / 2), py = mapY(r, y, b.mean);
    open ? cairo_line_to(cr, px, py) : cairo_move_to(cr, px, py);
    open = true;
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

struct Page {
  double height;
  double panelsTop;
  int legendRows;
  std::vector<LegendEntry> legend;
  PlotStyle style;
};

Page pageFor(const std::vector<PlotSeries>& series, size_t panels, PlotStyle style) {
  Page p;
  p.style = style;
  p.legend = legendEntries(series, style);
  p.legendRows = legendRows(p.legend);
  p.panelsTop = kTitleHeight + p.legendRows * kLegendRowHeight + 12;
  p.height = p.panelsTop + panels * kPanelHeight + (panels - 1) * kPanelGap + kBottom;
  return p;
}

void render(cairo_t* cr, const Page& page, const std::vector<PlotSeries>& series,
            const std::vector<int>& faps, const std::string& title) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  setFont(cr, 16, true);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  drawText(cr, title, kWidth / 2, 12, 0.5, 0.0);
  setFont(cr, kFontSize, false);
  layoutLegend(cr, page.legend, kTitleHeight, true);
  const Range x = timeRange(series);
  for (size_t i = 0; i < faps.size(); ++i) {
    const Rect r{kLeft, page.panelsTop + i * (kPanelHeight + kPanelGap), kWidth - kLeft - kRight,
                 kPanelHeight};
    const Range y = valueRange(series, faps[i]);
    const bool last = i + 1 == faps.size();
    drawAxes(cr, r, x, y, last);
    drawYLabel(cr, r, faps[i]);
    if (page.style == PlotStyle::kEnvelope) drawEnvelope(cr, r, x, y, series, faps[i]);
    for (size_t s = 0; page.style == PlotStyle::kCurves && s < series.size(); ++s) {
      setColour(cr, static_cast<int>(s));
      drawCurve(cr, r, x, y, *series[s].clip, faps[i]);
    }
    if (last) {
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      drawText(cr, "time [s]", r.x + r.w / 2, r.y + r.h + 28, 0.5, 0.0);
    }
  }
}

}  // namespace

void plotChannels(const std::vector<PlotSeries>& series, const std::vector<int>& faps,
                  const std::string& outPath, const std::string& title, PlotStyle style) {
  const PageFormat format = formatFor(outPath);
  if (series.empty()) throw InputError("plot: no clips to plot");
  if (faps.empty()) throw InputError("plot: no FAPs to plot");
  for (int fap : faps) {
    if (fap < 3 || fap > kFapCount) {
      throw InputError("plot: FAP " + std::to_string(fap) +
                       " cannot be plotted; choose low-level FAPs 3..68");
    }
  }
  const Page page = pageFor(series, faps.size(), style);
  const int height = static_cast<int>(std::ceil(page.height));
  writeFileAtomic(outPath, renderPage(format, kWidth, height, outPath,
                                      [&](cairo_t* cr) { render(cr, page, series, faps, title); }));
}

std::vector<int> parseFapList(const std::string& list) {
  std::vector<int> faps;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const size_t first = list.find_first_not_of(" \t", start);
    const size_t last = list.find_last_not_of(" \t", comma - 1);
    const std::string item =
        first < comma && last != std::string::npos ? list.substr(first, last + 1 - first) : "";
    std::optional<int> fap = fapByName(item);
    if (!fap && !item.empty() && item.find_first_not_of("0123456789") == std::string::npos &&
        item.size() <= 2) {
      fap = std::stoi(item);
    }
    if (!fap || *fap < 3 || *fap > kFapCount) {
      throw InputError("unknown FAP '" + item +
                       "': give low-level FAP names or numbers 3..68, comma-separated; "
                       "`facemote info FILE` lists a file's FAPs by number and name");
    }
    faps.push_back(*fap);
    start = comma + 1;
  }
  return faps;
}

}  // namespace facemote
