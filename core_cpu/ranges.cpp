#include "core_cpu/ranges.h"

#include <algorithm>
#include <cmath>

#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/json_file.h"
#include "core_cpu/text_format.h"

namespace facemote {

using nlohmann::json;

namespace {

std::pair<double, double> parseRange(const json& value, const JsonPath& at) {
  if (!value.is_array() || value.size() != 2) at.fail("expected [lo, hi], found " + excerpt(value));
  const double lo = (at / "0").number(value[0]);
  const double hi = (at / "1").number(value[1]);
  if (lo > hi) at.fail("lo " + numberText(lo) + " is above hi " + numberText(hi));
  return {lo, hi};
}

Ranges rangesFromJson(const json& doc, const std::string& source) {
  const JsonPath root{source, ""};
  root.onlyKeys(doc, {"version", "ranges"});
  root.requireVersion1(doc);
  const JsonPath at = root / "ranges";
  const json& rows = root.member(doc, "ranges");
  at.requireObject(rows);
  Ranges ranges;
  for (const auto& [name, value] : rows.items()) {
    const auto fap = fapByName(name);
    if (!fap) (at / name).fail("unknown FAP name");
    if (*fap <= 2) (at / name).fail("high-level FAP; it has no value range");
    ranges.range[*fap - 1] = parseRange(value, at / name);
  }
  return ranges;
}

}  // namespace

Ranges parseRanges(const std::string& text, const std::string& source) {
  return rangesFromJson(parseJson(text, source), source);
}

Ranges loadRanges(const std::string& path) {
  return rangesFromJson(readJsonFile(path), path);
}

std::string formatRanges(const Ranges& ranges) {
  json rows = json::object();
  for (const FapInfo& f : fapTable()) {
    if (const auto& r = ranges.range[f.number - 1])
      rows[std::string(f.name)] = {r->first, r->second};
  }
  // nlohmann sorts object keys by name; the file stays diff-friendly either way.
  return json{{"version", 1}, {"ranges", rows}}.dump(2) + "\n";
}

void saveRanges(const Ranges& ranges, const std::string& path) {
  writeFileAtomic(path, formatRanges(ranges));
}

Ranges deriveRanges(const std::vector<Clip>& clips) {
  Ranges ranges;
  for (const FapInfo& info : fapTable()) {
    if (!info.affected) continue;
    std::optional<std::pair<double, double>>& r = ranges.range[info.number - 1];
    for (const Clip& clip : clips) {
      for (int f = 0; f < clip.frames; ++f) {
        if (!clip.masked(f, info.number)) continue;
        const double v = clip.value(f, info.number);
        r = r ? std::pair{std::min(r->first, v), std::max(r->second, v)} : std::pair{v, v};
      }
    }
  }
  return ranges;
}

std::optional<std::pair<double, double>> caricatureBounds(const Ranges& ranges, int fap) {
  const auto& r = ranges.range[fap - 1];
  if (!r) return std::nullopt;
  const double k = ranges.caricature;
  return std::pair{std::min(k * r->first, r->first), std::max(k * r->second, r->second)};
}

void validateCaricature(double caricature) {
  if (!std::isfinite(caricature) || caricature < 1) {
    throw InputError("caricature factor " + numberText(caricature) + " must be >= 1");
  }
}

}  // namespace facemote
