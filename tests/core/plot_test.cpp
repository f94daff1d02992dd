// `facemote plot`'s library: valid PNG and SVG files, curves only where masked in, clear errors and
// no partial files.
#include "plot/plot.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {
namespace fs = std::filesystem;

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

size_t fileCount(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

struct Png {
  int width = 0;
  int height = 0;
  std::vector<uint32_t> pixels;  // 0x00RRGGBB
};

// Reads a PNG back with cairo; an unreadable file gives width 0.
Png loadPng(const std::string& path) {
  Png png;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    png.width = cairo_image_surface_get_width(s);
    png.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < png.height; ++y) {
      const auto* row = reinterpret_cast<const uint32_t*>(data + y * stride);
      png.pixels.insert(png.pixels.end(), row, row + png.width);
    }
  }
  cairo_surface_destroy(s);
  return png;
}

// Pixels within 40 per channel of `rgb` (the first series' blue is 31,119,180) in columns
// [x0, x1): antialiased line centres come close, greys and whites do not.
int pixelsNear(const Png& png, uint32_t rgb, int x0, int x1) {
  auto channel = [](uint32_t v, int shift) { return static_cast<int>((v >> shift) & 0xff); };
  int n = 0;
  for (int y = 0; y < png.height; ++y) {
    for (int x = x0; x < x1; ++x) {
      const uint32_t p = png.pixels[static_cast<size_t>(y) * png.width + x] & 0xffffff;
      bool near = true;
      for (int shift : {0, 8, 16})
        near = near && std::abs(channel(p, shift) - channel(rgb, shift)) < 40;
      n += near ? 1 : 0;
    }
  }
  return n;
}

constexpr uint32_t kBlue = 0x1f77b4;    // first series
constexpr uint32_t kOrange = 0xff7f0e;  // second series

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::tempDir();
    beg_ = readFap(test::sharedDataDir() + "/xface/beg.fap");
    joy_ = readFap(test::sharedDataDir() + "/xface/joy.fap");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<PlotSeries> both() const { return {{"beg.fap", &beg_}, {"joy.fap", &joy_}}; }

  std::string dir_;
  Clip beg_, joy_;
};

TEST_F(PlotTest, WritesAPngCairoCanReadWithBothCurves) {
  const std::string path = dir_ + "/plot.png";
  plotChannels(both(), {3, 12, 19}, path, "beg vs joy");
  EXPECT_EQ(readBytes(path).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const Png png = loadPng(path);
  ASSERT_EQ(png.width, 960);
  EXPECT_GT(png.height, 600) << "three panels of ~190 px each";
  EXPECT_GT(pixelsNear(png, kBlue, 0, png.width), 500);
  EXPECT_GT(pixelsNear(png, kOrange, 0, png.width), 500);
  EXPECT_EQ(fileCount(dir_), 1u) << "no temporary file left beside the plot";
}

TEST_F(PlotTest, MorePanelsMakeATallerPage) {
  plotChannels(both(), {3}, dir_ + "/one.png", "one");
  plotChannels(both(), {3, 12}, dir_ + "/two.png", "two");
  EXPECT_GT(loadPng(dir_ + "/two.png").height, loadPng(dir_ + "/one.png").height + 150);
}

TEST_F(PlotTest, WritesAnSvg) {
  const std::string path = dir_ + "/plot.SVG";
  plotChannels(both(), {3, 19}, path, "svg");
  const std::string svg = readBytes(path);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos) << "the stream was finished";
}

// A FAP masked in on the first half only is drawn on the left half only: the right part of the
// page holds no pixel of the curve's colour (the legend swatch is at the top left).
TEST_F(PlotTest, DrawsOnlyWhereMaskedIn) {
  Clip clip;
  clip.resize(100);
  for (int f = 0; f < 100; ++f) {
    clip.value(f, 3) = static_cast<float>(f % 10 * 20);
    clip.setMasked(f, 3, f < 50);
  }
  holdMaskedOut(clip);
  const std::string path = dir_ + "/gap.png";
  plotChannels({{"half", &clip}}, {3}, path, "gap");
  const Png png = loadPng(path);
  ASSERT_EQ(png.width, 960);
  EXPECT_GT(pixelsNear(png, kBlue, 0, png.width / 2), 100);
  EXPECT_EQ(pixelsNear(png, kBlue, png.width * 6 / 10, png.width), 0);
}

TEST_F(PlotTest, UnknownExtensionIsRefusedAndWritesNothing) {
  try {
    plotChannels(both(), {3}, dir_ + "/plot.jpg", "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(".svg or .png"), std::string::npos) << e.what();
  }
  EXPECT_EQ(fileCount(dir_), 0u);
}

TEST_F(PlotTest, HighLevelFapsAndEmptyInputsAreRefused) {
  EXPECT_THROW(plotChannels(both(), {1}, dir_ + "/p.png", "x"), InputError);
  EXPECT_THROW(plotChannels(both(), {}, dir_ + "/p.png", "x"), InputError);
  EXPECT_THROW(plotChannels({}, {3}, dir_ + "/p.png", "x"), InputError);
  EXPECT_EQ(fileCount(dir_), 0u);
}

TEST_F(PlotTest, MissingDirectoryFailsWithoutLeavingFiles) {
  EXPECT_ANY_THROW(plotChannels(both(), {3}, dir_ + "/missing/p.png", "x"));
  EXPECT_EQ(fileCount(dir_), 0u);
}

TEST(PlotFapList, NamesAndNumbers) {
  EXPECT_EQ(parseFapList("open_jaw,raise_l_cornerlip"), (std::vector<int>{3, 12}));
  EXPECT_EQ(parseFapList("19, open_jaw ,48"), (std::vector<int>{19, 3, 48}));
}

TEST(PlotFapList, UnknownNamesSayHowToFindNames) {
  for (const char* bad : {"open_jaw,nope", "", "open_jaw,", "1", "69", "viseme", "3x"}) {
    try {
      parseFapList(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("facemote info"), std::string::npos) << e.what();
    }
  }
  try {
    parseFapList("open_jaw,nope");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'nope'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facemote
