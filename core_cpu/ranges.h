#pragma once
// A face model's movement ranges (the paper's preparative step, docs/algorithm.md Step C).
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core_cpu/clip.h"

namespace facemote {

struct Ranges {
  // range[fap - 1]: [lo, hi] of FAP `fap` on the model; absent FAPs are not clamped.
  std::array<std::optional<std::pair<double, double>>, kFapCount> range{};
  double caricature = 1;  // kappa >= 1: the ranges may be exceeded by this factor
};

// {"version": 1, "ranges": {"open_jaw": [lo, hi], ...}}: FAP names 3..68, finite lo <= hi.
// `source` names the document in errors. Throws InputError naming the file and JSON path.
Ranges parseRanges(const std::string& text, const std::string& source);
// Reads and parses a ranges file.
Ranges loadRanges(const std::string& path);
// The same document, FAPs in number order; parseRanges(formatRanges(r)) == r for the ranges.
std::string formatRanges(const Ranges& ranges);
// Writes formatRanges atomically (writeFileAtomic).
void saveRanges(const Ranges& ranges, const std::string& path);
// Each affected FAP's min and max over the masked-in values of `clips`; FAPs never masked in
// are absent.
Ranges deriveRanges(const std::vector<Clip>& clips);
// The bounds Step C clamps FAP `fap` to, before widening to the input's own range:
// [min(kappa*lo, lo), max(kappa*hi, hi)] (a caricature never narrows a range). nullopt if absent.
std::optional<std::pair<double, double>> caricatureBounds(const Ranges& ranges, int fap);
// Throws InputError unless caricature is finite and >= 1.
void validateCaricature(double caricature);

}  // namespace facemote
