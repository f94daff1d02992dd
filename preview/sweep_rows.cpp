#include "preview/sweep_rows.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>

#include "core_cpu/effort.h"
#include "core_cpu/error.h"
#include "core_cpu/json_file.h"
#include "core_cpu/sweep_plan.h"
#include "core_cpu/text_format.h"

namespace facemote::preview {
namespace {

namespace fs = std::filesystem;
constexpr std::array<const char*, 4> kParameters{"space", "weight", "time", "flow"};
constexpr std::size_t kMaxLine = 65536;

struct Entry {
  std::size_t job = 0;
  std::string clip;
  std::string output;
  std::array<float, 4> effort{};
};

struct Condition {
  int parameter;  // index into kParameters
  float value;
};

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    items.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}

std::vector<std::size_t> parseJobs(const std::string& text) {
  std::vector<std::size_t> jobs;
  for (const std::string& item : splitCommas(text)) {
    std::size_t job = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), job);
    if (ec != std::errc() || end != item.data() + item.size()) {
      throw InputError("--jobs: expected job numbers like 0,5,9, found '" + item + "'");
    }
    if (std::find(jobs.begin(), jobs.end(), job) != jobs.end()) {
      throw InputError("--jobs: job " + item + " is given twice");
    }
    jobs.push_back(job);
    if (jobs.size() > kMaxRows) throw InputError("--jobs: at most 32 jobs");
  }
  return jobs;
}

std::vector<Condition> parseWhere(const std::string& text) {
  std::vector<Condition> conditions;
  for (const std::string& item : splitCommas(text)) {
    const std::size_t eq = item.find('=');
    const std::string name = item.substr(0, eq);
    const auto it = std::find(kParameters.begin(), kParameters.end(), name);
    if (eq == std::string::npos || it == kParameters.end()) {
      throw InputError("--where: expected PARAMETER=VALUE (space, weight, time or flow), found '" +
                       item + "'");
    }
    const double v = parseEffortValue(item.substr(eq + 1), "--where " + name);
    conditions.push_back({static_cast<int>(it - kParameters.begin()), static_cast<float>(v)});
  }
  return conditions;
}

Entry parseEntry(const std::string& line, const std::string& source) {
  const nlohmann::json doc = parseJson(line, source);
  const JsonPath at{source, ""};
  at.requireObject(doc);
  Entry e;
  const nlohmann::json& job = at.member(doc, "job");
  if (!job.is_number_unsigned()) (at / "job").fail("expected a job number >= 0");
  e.job = job.get<std::size_t>();
  for (const char* key : {"clip", "output"}) {
    const nlohmann::json& v = at.member(doc, key);
    if (!v.is_string()) (at / key).fail("expected a path");
    (key == std::string("clip") ? e.clip : e.output) = v.get<std::string>();
  }
  for (std::size_t p = 0; p < 4; ++p) {
    e.effort[p] = static_cast<float>((at / kParameters[p]).number(at.member(doc, kParameters[p])));
  }
  return e;
}

// Calls `visit` with each entry of the manifest, in file order.
template <typename Visit>
void readManifest(const std::string& path, Visit&& visit) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open (is this a sweep directory?)");
  std::vector<char> buffer(kMaxLine);
  for (int line = 1; in.getline(buffer.data(), kMaxLine) || in.gcount() > 0; ++line) {
    if (in.fail() && !in.eof()) throw InputError(path, line, "expected a line of at most 64 KiB");
    const std::string text(buffer.data());
    if (text.find_first_not_of(" \t\r") != std::string::npos) {
      visit(parseEntry(text, path + ":" + std::to_string(line)));
    }
    if (in.eof()) break;
  }
}

bool matches(const Entry& e, const std::vector<Condition>& conditions) {
  return std::all_of(conditions.begin(), conditions.end(),
                     [&](const Condition& c) { return e.effort[c.parameter] == c.value; });
}

std::vector<Entry> pickEntries(const std::string& manifest, const std::optional<std::string>& jobs,
                               const std::optional<std::string>& where) {
  const std::vector<std::size_t> wanted = jobs ? parseJobs(*jobs) : std::vector<std::size_t>{};
  const std::vector<Condition> conditions = where ? parseWhere(*where) : std::vector<Condition>{};
  std::map<std::size_t, Entry> found;
  std::size_t listed = 0;
  readManifest(manifest, [&](Entry e) {
    ++listed;
    const bool pick = jobs ? std::find(wanted.begin(), wanted.end(), e.job) != wanted.end()
                           : matches(e, conditions);
    if (pick && found.size() <= kMaxRows) found.emplace(e.job, std::move(e));
  });
  std::vector<Entry> picked;
  for (std::size_t job : wanted) {
    if (!found.count(job)) {
      throw InputError(
          manifest, 0,
          "lists no job " + std::to_string(job) + " (it lists " + countText(listed, "job") + ")");
    }
    picked.push_back(found.at(job));
  }
  if (!jobs)
    for (auto& [job, e] : found) picked.push_back(std::move(e));
  if (picked.empty()) {
    throw InputError(manifest, 0, "no job matches --where " + where.value_or(""));
  }
  return picked;
}

}  // namespace

std::vector<RowSource> sweepRows(const std::string& dir, const std::optional<std::string>& jobs,
                                 const std::optional<std::string>& where) {
  if (jobs && where) throw InputError("preview: give --jobs or --where, not both");
  const std::string manifest = (fs::path(dir) / "manifest.jsonl").string();
  const std::vector<Entry> picked = pickEntries(manifest, jobs, where);
  std::vector<RowSource> rows;
  for (const Entry& e : picked) {
    const bool seen =
        std::any_of(rows.begin(), rows.end(), [&](const RowSource& r) { return r.path == e.clip; });
    if (!seen) rows.push_back({e.clip, fs::path(e.clip).filename().string() + " (input)", {}});
  }
  for (const Entry& e : picked) {
    rows.push_back({(fs::path(dir) / e.output).string(),
                    "job " + std::to_string(e.job) + ": " + fs::path(e.clip).stem().string(),
                    Effort{e.effort[0], e.effort[1], e.effort[2], e.effort[3]}});
  }
  if (rows.size() > kMaxRows) {
    throw InputError(manifest, 0,
                     "the jobs picked make more than 32 rows; pick fewer with --jobs "
                     "or --where");
  }
  return rows;
}

}  // namespace facemote::preview
