#pragma once
// The in-memory FAP clip: frames x 68 float values plus masks, laid out to batch well.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core_cpu/fap_table.h"

namespace facemote {

// How the source file was written; reported by `facemote info`, never needed to write a file.
struct Dialect {
  int maskWidth = 68;           // 68, or 69 as Greta writes
  bool decimals = false;        // some value was written with a fractional part
  bool comments = false;        // '#' lines were present
  bool crlf = false;            // CRLF line endings
  bool trailingSpaces = false;  // mask/value lines end in a space
};

inline constexpr int kVisemeFields = 4;      // FAP 1: select1, select2, blend, def
inline constexpr int kExpressionFields = 6;  // FAP 2: select1, intensity1, select2, intensity2,
                                             //        init_face, def

// Fields a masked-in FAP has on a value line: 4 for FAP 1, 6 for FAP 2, 1 for every other.
inline int fapFieldCount(int fap) {
  return fap == 1 ? kVisemeFields : fap == 2 ? kExpressionFields : 1;
}

struct Clip {
  std::string version = "2.1";
  std::string name = "facemote";  // header name; may contain spaces when read
  double fps = 25.0;
  int frames = 0;
  // values[f * kFapCount + (fap - 1)]. Index 0 and 1 (FAPs 1 and 2) are unused (0): their fields
  // live in viseme/expression. A masked-out value holds the last masked-in value of its FAP (0
  // before the first one), as an MPEG-4 decoder shows it; see docs/algorithm.md.
  std::vector<float> values;
  std::vector<uint8_t> mask;  // mask[f * kFapCount + (fap - 1)] is 0 or 1
  std::vector<std::array<float, kVisemeFields>> viseme;          // per frame; meaningful if masked
  std::vector<std::array<float, kExpressionFields>> expression;  // per frame; meaningful if masked
  Dialect dialect;

  float value(int frame, int fap) const { return values[index(frame, fap)]; }
  float& value(int frame, int fap) { return values[index(frame, fap)]; }
  bool masked(int frame, int fap) const { return mask[index(frame, fap)] != 0; }
  static size_t index(int frame, int fap) {
    return static_cast<size_t>(frame) * kFapCount + static_cast<size_t>(fap - 1);
  }
  // Sizes every per-frame array for `n` frames, zero-filled.
  void resize(int n) {
    frames = n;
    values.assign(static_cast<size_t>(n) * kFapCount, 0.0f);
    mask.assign(static_cast<size_t>(n) * kFapCount, 0);
    viseme.assign(n, {});
    expression.assign(n, {});
  }
};

// Fills masked-out values with the last masked-in value of the same FAP (0 before the first).
// The one place the meaning of a masked-out value is decided.
void holdMaskedOut(Clip& clip);

}  // namespace facemote
