#include "plot/cairo_output.h"

#include <cairo-svg.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace facemote {
namespace {

cairo_status_t appendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void checkSurface(cairo_surface_t* surface, const std::string& path) {
  const cairo_status_t status = cairo_surface_status(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path + ": cairo: " + cairo_status_to_string(status));
  }
}

}  // namespace

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

void setFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void drawText(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - e.x_bearing - ax * e.width, y - e.y_bearing - ay * e.height);
  cairo_show_text(cr, text.c_str());
}

double textWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

std::string fitText(cairo_t* cr, const std::string& text, double width) {
  if (textWidth(cr, text) <= width) return text;
  std::string cut = text;
  while (!cut.empty()) {
    // Drops one UTF-8 character: its continuation bytes, then its lead byte.
    while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80) cut.pop_back();
    if (!cut.empty()) cut.pop_back();
    if (textWidth(cr, cut + "...") <= width) return cut + "...";
  }
  return "";
}

SurfacePtr pageSurface(PageFormat format, int width, int height, std::string& bytes,
                       const std::string& path) {
  SurfacePtr surface(format == PageFormat::kSvg
                         ? cairo_svg_surface_create_for_stream(appendBytes, &bytes, width, height)
                         : cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
                     cairo_surface_destroy);
  checkSurface(surface.get(), path);
  return surface;
}

void finishPage(PageFormat format, cairo_surface_t* surface, std::string& bytes,
                const std::string& path) {
  if (format == PageFormat::kPng &&
      cairo_surface_write_to_png_stream(surface, appendBytes, &bytes) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path + ": cairo could not encode the PNG");
  }
  cairo_surface_finish(surface);  // flushes the SVG stream
  checkSurface(surface, path);
}

}  // namespace facemote
