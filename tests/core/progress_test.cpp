// The progress line: what it says, at most one draw per 100 ms, erased at the end, and never
// drawn when disabled or (auto) when stderr is not a terminal.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cli/progress.h"
#include "tests/core/error_support.h"

namespace facemote::cli {
namespace {

using namespace std::chrono_literals;

// What `draw` writes through a ProgressLine on a temporary file.
std::string captured(ProgressMode mode, const std::function<void(ProgressLine&)>& draw) {
  std::FILE* file = std::tmpfile();
  {
    ProgressLine line(mode, "sweep", 100, file);
    draw(line);
  }
  std::rewind(file);
  std::string text;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, file)) text.append(buffer, n);
  std::fclose(file);
  return text;
}

TEST(Progress, TheLineSaysJobsRateAndEta) {
  const ProgressLine line(ProgressMode::kNever, "sweep", 1440, stderr);
  EXPECT_EQ(line.text(120, 1.2e6, 1.0), "sweep: 120/1440 jobs (8%), 1.2e+06 samples/s, ETA 0:11");
  EXPECT_EQ(line.text(0, 0, 0), "sweep: 0/1440 jobs (0%), 0 samples/s, ETA ?");
  EXPECT_EQ(line.text(1, 10, 10), "sweep: 1/1440 jobs (0%), 1 samples/s, ETA 3:59:50");
}

TEST(Progress, AtMostTenDrawsASecondThenErased) {
  const std::string text = captured(ProgressMode::kAlways, [](ProgressLine& line) {
    const auto start = ProgressLine::Clock::now();
    for (int ms = 0; ms < 1000; ++ms) line.update(ms / 10, ms, start + ms * 1ms);
    line.finish();
  });
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 10 + 1);  // 10 draws, one erase
  EXPECT_TRUE(text.ends_with("\r\033[K"));
  EXPECT_EQ(text.find('\n'), std::string::npos);
}

TEST(Progress, NeverOrNotATerminalDrawsNothing) {
  for (ProgressMode mode : {ProgressMode::kNever, ProgressMode::kAuto}) {
    EXPECT_EQ(captured(mode,
                       [](ProgressLine& line) {
                         line.update(1, 1);
                         line.finish();
                       }),
              "");
  }
}

TEST(Progress, ModesAreParsed) {
  EXPECT_EQ(parseProgressMode("always"), ProgressMode::kAlways);
  EXPECT_NE(test::inputErrorOf([] {
              parseProgressMode("yes");
            }).find("--progress: expected auto, always or never, got 'yes'"),
            std::string::npos);
}

}  // namespace
}  // namespace facemote::cli
