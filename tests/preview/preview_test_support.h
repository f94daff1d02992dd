#pragma once
// Shared by the preview tests: one face drawn into an image in memory, and pixel helpers.
#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "preview/face_draw.h"
#include "preview/face_model.h"
#include "preview/face_pose.h"

namespace facemote::preview::support {

// The default face the tests draw and pose.
inline const FaceModel& face() {
  return defaultFaceModel();
}

struct Image {
  int width = 0, height = 0;
  std::vector<uint32_t> pixels;  // 0x00RRGGBB, row-major
  uint32_t at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

// Copies a cairo RGB24/ARGB32 image surface's pixels.
inline Image imageOf(cairo_surface_t* surface) {
  cairo_surface_flush(surface);
  Image image;
  image.width = cairo_image_surface_get_width(surface);
  image.height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) image.pixels.push_back(row[x] & 0xffffff);
  }
  return image;
}

// Reads a PNG with cairo; width 0 when it cannot.
inline Image readPng(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Image image;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) image = imageOf(s);
  cairo_surface_destroy(s);
  return image;
}

// `values` drawn on `face` into a size x size image; `cell` receives the transform used.
inline Image drawCell(const FaceModel& face, const FapValues& values, int size,
                      CellTransform* cell = nullptr) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, size, size);
  cairo_t* cr = cairo_create(s);
  const CellTransform t = fitCell(face, 0, 0, size);
  drawFace(cr, face, poseFace(face, values), t);
  cairo_destroy(cr);
  Image image = imageOf(s);
  cairo_surface_destroy(s);
  if (cell) *cell = t;
  return image;
}

// A palette colour as an 8-bit 0x00RRGGBB pixel.
inline uint32_t pixelOf(const Rgb& c) {
  auto byte = [](double v) { return static_cast<uint32_t>(std::lround(v * 255)); };
  return byte(c.r) << 16 | byte(c.g) << 8 | byte(c.b);
}

inline int channel(uint32_t rgb, int shift) {
  return static_cast<int>((rgb >> shift) & 0xff);
}

// The largest difference of one colour channel between two pixels.
inline int channelDistance(uint32_t a, uint32_t b) {
  int d = 0;
  for (int shift : {0, 8, 16}) d = std::max(d, std::abs(channel(a, shift) - channel(b, shift)));
  return d;
}

// Pixels in [x0, x1) x [y0, y1) within `tolerance` per channel of `rgb`.
inline int countNear(const Image& image, uint32_t rgb, int x0, int y0, int x1, int y1,
                     int tolerance) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x)
      n += channelDistance(image.at(x, y), rgb) <= tolerance;
  return n;
}

// The FAP values with one FAP set.
inline FapValues only(int fap, double value) {
  FapValues v{};
  v[fap - 1] = value;
  return v;
}

}  // namespace facemote::preview::support
