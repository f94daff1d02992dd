#pragma once
// Cairo pieces shared by the channel plots (plot/) and the face preview (preview/): owning
// handles, text placed by an anchor, and rendering a page into memory for an atomic write.
#include <cairo.h>

#include <memory>
#include <string>

namespace facemote {

using CairoPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;
using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

// A file's extension in lower case, with its dot (".png"), or "".
std::string lowerExtension(const std::string& path);

void setFont(cairo_t* cr, double size, bool bold);
// Draws `text` with its anchor at (x, y): ax/ay are 0 (left/top), 0.5 (centre), 1 (right/bottom).
void drawText(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay);
// The advance of `text` in the current font.
double textWidth(cairo_t* cr, const std::string& text);
// `text`, cut at a character boundary and ended with "..." when wider than `width`.
std::string fitText(cairo_t* cr, const std::string& text, double width);

enum class PageFormat { kSvg, kPng };

// Renders a width x height page with `draw` into PNG or SVG bytes; throws std::runtime_error
// naming `path` when cairo fails.
template <typename Draw>
std::string renderPage(PageFormat format, int width, int height, const std::string& path,
                       Draw&& draw);

// The untemplated part of renderPage: a surface for the format that appends to `bytes`.
SurfacePtr pageSurface(PageFormat format, int width, int height, std::string& bytes,
                       const std::string& path);
// Encodes a PNG page (SVG needs nothing) and finishes the surface; checks its status.
void finishPage(PageFormat format, cairo_surface_t* surface, std::string& bytes,
                const std::string& path);

template <typename Draw>
std::string renderPage(PageFormat format, int width, int height, const std::string& path,
                       Draw&& draw) {
  std::string bytes;
  SurfacePtr surface = pageSurface(format, width, height, bytes, path);
  {
    CairoPtr cr(cairo_create(surface.get()), cairo_destroy);
    draw(cr.get());
  }
  finishPage(format, surface.get(), bytes, path);
  return bytes;
}

}  // namespace facemote
