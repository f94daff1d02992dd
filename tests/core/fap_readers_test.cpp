// The dialects written for each known player (core_cpu/fap_dialect.h), read back through an
// emulation of that player's parser (the rules in ../shared/data/fap/README.md and
// docs/fap-format.md, "Dialects written"): each player reads what facemote meant, and the default
// warns exactly when a player would read something else.
#include "core_cpu/fap_dialect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "tests/test_data.h"

namespace facemote {
namespace {

// What a player shows: its frame rate and, per frame, the low-level FAPs it read a value for.
struct PlayerView {
  double fps = 0;
  std::vector<std::map<int, double>> frames;
  bool operator==(const PlayerView&) const = default;
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// Xface: the header's name one token and fps stored as an integer; 68 mask entries; values with
// atof; FAP 1 and 2 with their 4 and 6 fields (the standard's).
PlayerView readAsXface(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = words(line);
  PlayerView view{static_cast<double>(static_cast<int>(std::atof(header.at(2).c_str()))), {}};
  while (std::getline(in, line)) {
    const std::vector<std::string> mask = words(line);
    std::getline(in, line);
    const std::vector<std::string> values = words(line);
    std::map<int, double> frame;
    std::size_t at = 1;  // after the frame number
    for (int fap = 1; fap <= kFapCount; ++fap) {
      if (mask.at(fap - 1) != "1") continue;
      if (fap >= 3) frame[fap] = std::atof(values.at(at).c_str());
      at += fap == 1 ? 4 : fap == 2 ? 6 : 1;
    }
    view.frames.push_back(frame);
  }
  return view;
}

// Greta: plays at 25 fps whatever the header says; Integer.parseInt, one value per masked-in FAP
// (FAP 1 and 2 included), on strictly alternating mask and value lines.
PlayerView readAsGreta(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  PlayerView view{25, {}};
  while (std::getline(in, line)) {
    const std::vector<std::string> mask = words(line);
    std::getline(in, line);
    const std::vector<std::string> values = words(line);
    std::map<int, double> frame;
    std::size_t at = 1;
    for (int fap = 1; fap <= kFapCount; ++fap) {
      if (mask.at(fap - 1) != "1") continue;
      const std::string& token = values.at(at++);
      EXPECT_EQ(token.find_first_not_of("-0123456789"), std::string::npos) << "parseInt: " << token;
      if (fap >= 3) frame[fap] = std::stoi(token);
    }
    view.frames.push_back(frame);
  }
  return view;
}

// What facemote means by `clip`: its fps, and each masked-in low-level FAP's rounded value.
PlayerView meant(const Clip& clip) {
  PlayerView view{clip.fps, {}};
  for (int f = 0; f < clip.frames; ++f) {
    std::map<int, double> frame;
    for (int fap = 3; fap <= kFapCount; ++fap)
      if (clip.masked(f, fap)) frame[fap] = std::round(clip.value(f, fap)) + 0.0;
    view.frames.push_back(frame);
  }
  return view;
}

std::vector<Clip> sharedClips() {
  std::vector<Clip> clips;
  for (const std::string& path : test::allSharedFiles()) clips.push_back(readFap(path));
  return clips;
}

TEST(FapReaders, EachPlayerReadsItsDialectAsMeant) {
  for (const Clip& clip : sharedClips()) {
    if (clip.fps == std::floor(clip.fps)) {
      const std::string xface = formatFap(clipForDialect(clip, WriteDialect::kXface, "x"));
      EXPECT_EQ(readAsXface(xface), meant(clip)) << clip.name;
    } else {
      EXPECT_THROW(checkDialect(clip, WriteDialect::kXface, "x"), InputError) << clip.name;
    }
    if (clip.fps == 25) {
      const std::string greta = formatFap(clipForDialect(clip, WriteDialect::kGreta, "x"));
      EXPECT_EQ(readAsGreta(greta), meant(clip)) << clip.name;
    } else {
      EXPECT_THROW(checkDialect(clip, WriteDialect::kGreta, "x"), InputError) << clip.name;
    }
  }
}

TEST(FapReaders, TheDefaultWarnsExactlyWhenAPlayerWouldMisread) {
  int warned = 0;
  for (const Clip& clip : sharedClips()) {
    const std::string text = formatFap(clip);  // the standard dialect, as written by default
    const bool misread = readAsXface(text) != meant(clip) || readAsGreta(text) != meant(clip);
    EXPECT_EQ(!misreadings(clip).empty(), misread) << clip.name;
    warned += misread;
  }
  EXPECT_GE(warned, 2);  // the FAP 1/2 file and the 29.97 fps file, at least
}

}  // namespace
}  // namespace facemote
