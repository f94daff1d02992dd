// Contact sheets: the layout, each cell drawn as a lone face would be, the times of the columns,
// and the undrawn FAPs listed; bad requests refused before anything is written.
#include "preview/contact_sheet.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core_cpu/fap_io.h"
#include "tests/core/error_support.h"
#include "tests/preview/preview_test_support.h"
#include "tests/test_data.h"

namespace facemote::preview {
namespace {

namespace fs = std::filesystem;

std::vector<PreviewRow> realRows(std::initializer_list<const char*> names) {
  std::vector<PreviewRow> rows;
  for (const char* name : names) {
    rows.push_back({name, {}, readFap(facemote::test::sharedDataDir() + "/xface/" + name)});
  }
  return rows;
}

TEST(ContactSheet, EachCellIsTheFaceAtItsTime) {
  const std::vector<PreviewRow> rows = realRows({"beg.fap", "joy.fap"});
  const std::vector<double> times{0, 1.7, 3.1};
  const std::string path = facemote::test::tempDir() + "/sheet.png";
  writeSheet(path, defaultFaceModel(), rows, times, 128);
  const support::Image sheet = support::readPng(path);
  const SheetLayout layout = sheetLayout(2, 3, 128);
  ASSERT_EQ(sheet.width, layout.width);
  ASSERT_EQ(sheet.height, layout.height);
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) {
      SCOPED_TRACE("row " + std::to_string(r) + " column " + std::to_string(c));
      const Clip& clip = rows[r].clip;
      const support::Image lone =
          support::drawCell(defaultFaceModel(), fapValuesAt(clip, frameAt(clip, times[c])), 128);
      const CellTransform cell = layout.cellAt(defaultFaceModel(), r, c);
      int worst = 0;
      for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x)
          worst = std::max(worst, support::channelDistance(
                                      lone.at(x, y), sheet.at(static_cast<int>(cell.left) + x,
                                                              static_cast<int>(cell.top) + y)));
      EXPECT_LE(worst, 1);  // the same drawing moved by whole pixels
    }
  }
}

TEST(ContactSheet, SvgIsAFinishedDocument) {
  const std::string path = facemote::test::tempDir() + "/sheet.svg";
  writeSheet(path, defaultFaceModel(), realRows({"beg.fap"}), {0, 1}, 96);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
}

TEST(ContactSheet, RefusedSheetsWriteNothing) {
  const std::string dir = facemote::test::tempDir();
  const auto rows = realRows({"beg.fap"});
  EXPECT_NE(test::inputErrorOf([&] {
              writeSheet(dir + "/s.jpg", defaultFaceModel(), rows, {0}, 96);
            }).find("s.jpg: unknown sheet format '.jpg'; use .png or .svg"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf([] { sheetLayout(32, 64, 1024); }).find("at most 16384 a side"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(ContactSheet, RowsWithoutFramesAreRefused) {
  const std::string dir = facemote::test::tempDir();
  std::vector<PreviewRow> rows{{"empty", {}, Clip{}}};
  EXPECT_NE(test::inputErrorOf([&] {
              writeSheet(dir + "/s.png", defaultFaceModel(), rows, {0}, 96);
            }).find("empty: has no frames to draw"),
            std::string::npos);
  rows.clear();
  EXPECT_NE(test::inputErrorOf([&] {
              writeSheet(dir + "/s.png", defaultFaceModel(), rows, {0}, 96);
            }).find("expected 1 to 32 inputs, found 0"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(SheetTimes, EveryAtAndDefault) {
  EXPECT_EQ(everyTimes(0.5, 4.24), (std::vector<double>{0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4}));
  EXPECT_EQ(everyTimes(0.04, 0.08).size(), 3u);  // 0.08 / 0.04 is 1.9999999999999998
  EXPECT_NE(test::inputErrorOf([] { everyTimes(0.01, 100); }).find("at most 64"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf([] { everyTimes(0, 1); }).find("--every: expected seconds > 0"),
            std::string::npos);
  EXPECT_EQ(listedTimes("0,1.5,4.24", 4.24), (std::vector<double>{0, 1.5, 4.24}));
  EXPECT_NE(test::inputErrorOf([] {
              listedTimes("5", 4.24);
            }).find("--at: 5 s is after the last frame of every input (4.24 s)"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf([] {
              listedTimes("1,x", 4.24);
            }).find("--at: 'x' is not a time in seconds >= 0"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf([] { listedTimes("-1", 4.24); }).find("'-1'"), std::string::npos);
  const std::vector<double> d = defaultTimes(4.24);
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(d.front(), 0);
  EXPECT_DOUBLE_EQ(d.back(), 4.24);
  EXPECT_EQ(defaultTimes(0), std::vector<double>{0});
}

TEST(SheetTimes, FrameAtIsTheFrameShowing) {
  Clip clip;
  clip.fps = 25;
  clip.resize(107);
  EXPECT_EQ(frameAt(clip, 0), 0);
  EXPECT_EQ(frameAt(clip, 3 / 25.0), 3);  // exactly at a frame's start
  EXPECT_EQ(frameAt(clip, 3.99 / 25.0), 3);
  EXPECT_EQ(frameAt(clip, 1000), 106);  // held after the end
  EXPECT_EQ(frameAt(clip, -1), 0);
  clip.fps = 29.97;
  EXPECT_EQ(frameAt(clip, 10 / 29.97), 10);
}

TEST(Undrawn, VisemesAndExpressionsAreListedOnce) {
  std::vector<PreviewRow> rows = realRows({"beg.fap"});
  EXPECT_TRUE(undrawnFaps(rows).empty());
  rows.push_back(
      {"hl",
       {},
       readFap(facemote::test::sharedDataDir() + "/dialects/high-level-and-comments.fap")});
  rows.push_back(rows.back());
  EXPECT_EQ(undrawnFaps(rows), (std::vector<int>{1, 2}));
  EXPECT_EQ(undrawnMessage({1, 44}),
            "not drawn: FAP 1 viseme, FAP 44 raise_tongue_tip (the preview draws no visemes, "
            "expressions or tongue)");
}

}  // namespace
}  // namespace facemote::preview
