#pragma once
// The modifier's tables (docs/algorithm.md, docs/tables.md): the primary functions A/B per element,
// the secondary blending weights, and the constants; plus the per-channel function derived from
// them, written so a shader can mirror it.
#include <array>
#include <string>

#include "core_cpu/effort.h"
#include "core_cpu/fap_table.h"

namespace facemote {

using ElementRow = std::array<double, kElementCount>;  // one value per Effort element k

// What a tables file may hold (docs/tables.md): each bound keeps a value meaningful and the work
// and the values it sets bounded. Slopes A in [0, kMaxSlope], offsets B in [-kMaxOffset,
// kMaxOffset] FAP units, Free phases in [-2, 2] (multiples of pi).
inline constexpr double kMaxSlope = 10;
inline constexpr double kMaxOffset = 1e5;
inline constexpr double kMaxTau0S = 1;
inline constexpr double kMaxSustainedK25 = 1000;
inline constexpr double kMaxQuickNMax = 100;
inline constexpr double kMaxFreeAmplitude = 4;
inline constexpr double kMaxFreeFrequencyHz = 25;
using PrimaryWeights = std::array<double, kPrimaryCount>;

// constants.json. Names as in the file.
struct Constants {
  double epsI0 = 0.1;            // initial intensity threshold, fraction of the channel's peak
  double tau0S = 0.2;            // initial time threshold (half-window), seconds
  double kAlpha = 0.5;           // alpha = 1 + kAlpha * flow
  double kBeta = 0.5;            // beta = 1 - kBeta * time
  double sustainedK25 = 12;      // box-filter passes at full Sustained, at 25 fps
  double quickNMax = 3;          // eq. 3 exponent at full Quick
  double freeAmplitude = 0.3;    // Free's sine, fraction of the local peak
  double freeFrequencyHz = 2.5;  // Free's sine frequency
  double phaseBrows = 0;         // Free's sine phases, radians (the file gives multiples of pi)
  double phaseCornerLips = 0;
  double phaseCheeks = 0;
};

struct Tables {
  std::array<ElementRow, kPrimaryCount> a{};  // slope A[i][k] of primary i at element k's extreme
  std::array<ElementRow, kPrimaryCount> b{};  // offset B[i][k], FAP units
  // weights[fap - 1][i]: secondary FAP's weights over the primaries. Filled for left and centre
  // secondaries only (a right FAP uses its left partner's row); all zero for "no weights".
  std::array<PrimaryWeights, kFapCount> weights{};
  Constants constants;
  // Where they came from, for messages: "the default tables", "the tables in DIR".
  std::string source = "tables made in memory";
};

// The defaults embedded in the binary (data/tables/*.json).
Tables defaultTables();
// DIR/primary.json, DIR/secondary.json and DIR/constants.json; all three are required (a partial
// directory would silently mix with defaults). Throws InputError naming the file and JSON path.
Tables loadTables(const std::string& dir);
// The three files loadTables(dir) reads: DIR/primary.json, DIR/secondary.json, DIR/constants.json.
std::array<std::string, 3> tableFiles(const std::string& dir);
// Parses the three documents; `*Source` name them in errors.
Tables parseTables(const std::string& primaryText, const std::string& primarySource,
                   const std::string& secondaryText, const std::string& secondarySource,
                   const std::string& constantsText, const std::string& constantsSource);

// The FAP whose function `fap` uses: its left partner if it is on the right, else itself.
int functionFap(int fap);
// Primary index (0..7) of functionFap(fap), or -1 if that is a secondary FAP.
int channelPrimary(int fap);
// Blending weights of functionFap(fap) (all zero for primaries and rows with no weights).
const PrimaryWeights& channelWeights(const Tables& tables, int fap);
// A_c[k]: the primary's A[i][k], or for a secondary 1 + sum_i w[i] * (A[i][k] - 1), summed in
// order i = 0..7 (docs/algorithm.md, Step M).
ElementRow channelSlopes(const Tables& tables, int fap);
// B_c[k]: the primary's B[i][k], or for a secondary sum_i w[i] * B[i][k], i = 0..7.
ElementRow channelOffsets(const Tables& tables, int fap);

}  // namespace facemote
