// Video through ffmpeg: what ffprobe reads back is what was asked, the first frame is the contact
// sheet's first cell, and a missing or failing ffmpeg is a clear error that leaves no file.
#include "preview/video.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "core_cpu/fap_io.h"
#include "preview/contact_sheet.h"
#include "tests/core/error_support.h"
#include "tests/preview/preview_test_support.h"
#include "tests/test_data.h"

namespace facemote::preview {
namespace {

namespace fs = std::filesystem;

std::vector<PreviewRow> rows() {
  const std::string x = facemote::test::sharedDataDir() + "/xface/";
  return {{"beg.fap", {}, readFap(x + "beg.fap")}, {"joy.fap", {"detail"}, readFap(x + "joy.fap")}};
}

// The standard output of `command`.
std::string run(const std::string& command) {
  std::string out;
  std::FILE* p = ::popen(command.c_str(), "r");
  if (!p) return out;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, p)) > 0;) out.append(buffer, n);
  ::pclose(p);
  return out;
}

// ffprobe's key=value lines for the first video stream, frames counted by decoding.
std::map<std::string, std::string> probe(const std::string& path) {
  const std::string text =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames -of default=nw=1 '" +
          path + "'");
  std::map<std::string, std::string> fields;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = text.substr(start, end - start);
    const size_t eq = line.find('=');
    if (eq != std::string::npos) fields[line.substr(0, eq)] = line.substr(eq + 1);
    start = end + 1;
  }
  return fields;
}

TEST(Video, Mp4IsWhatWasAsked) {
  const std::string path = facemote::test::tempDir() + "/clip.mp4";
  const VideoStats stats = writeVideo(path, defaultFaceModel(), rows(), 128);
  EXPECT_EQ(stats.frames, 108);  // joy.fap's 108 frames; beg.fap (107) holds its last
  const auto p = probe(path);
  EXPECT_EQ(p.at("codec_name"), "h264");
  EXPECT_EQ(p.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(p.at("width"), "256");
  EXPECT_EQ(p.at("height"), std::to_string(VideoLayout::kLabelBand + 128 + VideoLayout::kTimeBand));
  EXPECT_EQ(p.at("r_frame_rate"), "25/1");
  EXPECT_EQ(p.at("nb_read_frames"), "108");
  EXPECT_GT(stats.drawing, 0);
}

TEST(Video, WebmIsVp9) {
  const std::string path = facemote::test::tempDir() + "/clip.webm";
  writeVideo(path, defaultFaceModel(), rows(), 64);
  const auto p = probe(path);
  EXPECT_EQ(p.at("codec_name"), "vp9");
  EXPECT_EQ(p.at("width"), "128");
  EXPECT_EQ(p.at("r_frame_rate"), "25/1");
  EXPECT_EQ(p.at("nb_read_frames"), "108");
}

struct Difference {
  double mean = 0;        // mean channel difference, of 255
  double worstBlock = 0;  // the largest mean over an 8 x 8 block
};

// Frame 0 of `video` (decoded by ffmpeg) in the first input's cell against `sheet`'s cell.
Difference firstFrameAgainst(const std::string& video, const support::Image& sheet,
                             const CellTransform& sheetCell, int size) {
  const std::string rgb =
      run("ffmpeg -v error -i '" + video + "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -");
  const VideoLayout layout = videoLayout(2, size);
  EXPECT_EQ(rgb.size(), static_cast<size_t>(layout.width * layout.height * 3));
  if (rgb.size() != static_cast<size_t>(layout.width * layout.height * 3)) return {1e9, 1e9};
  std::vector<double> diff(static_cast<size_t>(size * size));
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const size_t i = (static_cast<size_t>(y + VideoLayout::kLabelBand) * layout.width + x) * 3;
      const uint32_t decoded = (uint32_t(uint8_t(rgb[i])) << 16) |
                               (uint32_t(uint8_t(rgb[i + 1])) << 8) | uint8_t(rgb[i + 2]);
      const uint32_t drawn =
          sheet.at(static_cast<int>(sheetCell.left) + x, static_cast<int>(sheetCell.top) + y);
      double sum = 0;
      for (int shift : {0, 8, 16})
        sum += std::abs(support::channel(decoded, shift) - support::channel(drawn, shift));
      diff[static_cast<size_t>(y) * size + x] = sum / 3;
    }
  }
  Difference d;
  for (double v : diff) d.mean += v / diff.size();
  for (int by = 0; by < size; by += 8) {
    for (int bx = 0; bx < size; bx += 8) {
      double block = 0;
      for (int y = by; y < by + 8; ++y)
        for (int x = bx; x < bx + 8; ++x) block += diff[static_cast<size_t>(y) * size + x] / 64;
      d.worstBlock = std::max(d.worstBlock, block);
    }
  }
  return d;
}

// The codec's error, measured: yuv420p stores 8-bit limited-range YUV, so even a flat colour
// comes back 1-3 levels off (the background 237,239,245 decodes as 236,236,244), and halving the
// chroma resolution blurs coloured edges (lips, iris, brows); H.264 at crf 18 adds little. Here
// that is a mean of 1.9 of 255 and at most 7.3 on any 8 x 8 block. The bounds (mean 3, block 16)
// leave room for other encoder versions; the same comparison against the cell at 1.7 s (mouth
// open, head turned) gives a mean of 10.6 and a block of 104, and fails both.
TEST(Video, FirstFrameIsTheSheetsFirstCell) {
  const std::string dir = facemote::test::tempDir();
  const int size = 128;
  writeVideo(dir + "/clip.mp4", defaultFaceModel(), rows(), size);
  writeSheet(dir + "/sheet.png", defaultFaceModel(), rows(), {0, 1.7}, size);
  const support::Image sheet = support::readPng(dir + "/sheet.png");
  const SheetLayout layout = sheetLayout(2, 2, size);
  const Difference same =
      firstFrameAgainst(dir + "/clip.mp4", sheet, layout.cellAt(defaultFaceModel(), 0, 0), size);
  std::printf("first frame vs first cell: mean %.3f, worst 8x8 block %.2f\n", same.mean,
              same.worstBlock);
  EXPECT_LT(same.mean, 3);
  EXPECT_LT(same.worstBlock, 16);
  const Difference other =
      firstFrameAgainst(dir + "/clip.mp4", sheet, layout.cellAt(defaultFaceModel(), 0, 1), size);
  std::printf("first frame vs the cell at 1.7 s: mean %.3f, worst 8x8 block %.2f\n", other.mean,
              other.worstBlock);
  EXPECT_TRUE(other.mean >= 3 && other.worstBlock >= 16);
}

// Runs `body` with PATH set to `path`, restoring it after.
template <typename Body>
void withPath(const std::string& path, Body&& body) {
  const std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", path.c_str(), 1);
  body();
  ::setenv("PATH", saved.c_str(), 1);
}

std::string runtimeErrorOf(const std::function<void()>& body) {
  try {
    body();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Video, MissingFfmpegNamesThePackageAndWritesNothing) {
  const std::string dir = facemote::test::tempDir();
  fs::create_directories(dir + "/empty-bin");
  std::string message;
  withPath(dir + "/empty-bin", [&] {
    message =
        runtimeErrorOf([&] { writeVideo(dir + "/clip.mp4", defaultFaceModel(), rows(), 64); });
  });
  EXPECT_NE(message.find("the ffmpeg program is not on PATH; install Debian's ffmpeg package "
                         "(apt-get install ffmpeg)"),
            std::string::npos)
      << message;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // empty-bin
}

TEST(Video, FailingFfmpegReportsItsMessageAndLeavesNoFile) {
  const std::string dir = facemote::test::tempDir();
  fs::create_directories(dir + "/bin");
  {
    std::ofstream script(dir + "/bin/ffmpeg");
    script << "#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 3\n";
  }
  fs::permissions(dir + "/bin/ffmpeg", fs::perms::owner_all);
  std::string message;
  withPath(dir + "/bin", [&] {
    message =
        runtimeErrorOf([&] { writeVideo(dir + "/clip.mp4", defaultFaceModel(), rows(), 64); });
  });
  EXPECT_NE(message.find("clip.mp4: "), std::string::npos) << message;
  EXPECT_NE(message.find("Unknown encoder libx264"), std::string::npos) << message;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // bin
}

TEST(Video, TheFirstInputsRateMustSuitAVideo) {
  std::vector<PreviewRow> r = rows();
  r[0].clip.fps = 0.5;
  EXPECT_NE(test::inputErrorOf([&] {
              videoTiming(r);
            }).find("beg.fap: has 0.500000 fps; a video takes its rate from the first input"),
            std::string::npos);
  r[0].clip.fps = 1000;  // joy.fap at 25 fps then lasts 4320 frames of 1/1000 s
  EXPECT_EQ(videoTiming(r).frames, 4320);
}

TEST(Video, LayoutsAreEvenAndBounded) {
  const VideoLayout l = videoLayout(3, 256);
  EXPECT_EQ(l.width % 2, 0);
  EXPECT_EQ(l.height % 2, 0);
  EXPECT_NE(test::inputErrorOf([] { videoLayout(2, 255); }).find("an even cell size"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf([] { videoLayout(32, 1024); }).find("at most 8192"),
            std::string::npos);
}

}  // namespace
}  // namespace facemote::preview
