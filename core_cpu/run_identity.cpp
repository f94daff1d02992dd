#include "core_cpu/run_identity.h"

#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/json_file.h"
#include "core_cpu/sweep_plan.h"

namespace facemote {
namespace {

std::string shown(const nlohmann::ordered_json& value) {
  return excerpt(nlohmann::json::parse(value.dump()));
}

}  // namespace

std::size_t runJobs(const RunIdentity& identity, const std::string& path) {
  if (!identity.is_object() || !identity.contains("jobs") ||
      !identity["jobs"].is_number_unsigned() ||
      identity["jobs"].get<std::uint64_t>() > kMaxSweepJobs) {
    throw InputError(path, 0,
                     "expected \"jobs\": an integer from 0 to " + std::to_string(kMaxSweepJobs));
  }
  return identity["jobs"].get<std::size_t>();
}

std::optional<RunIdentity> readRunIdentity(const Directory& dir) {
  const std::optional<std::string> text = readFileAt(dir, kRunFile, kMaxRunFile);
  if (!text) return std::nullopt;
  const std::string path = dir.pathOf(kRunFile);
  parseJson(*text, path);  // the checks on depth and duplicate keys, with the file named
  RunIdentity identity = RunIdentity::parse(*text);
  if (!identity.is_object()) throw InputError(path, 0, "expected a JSON object");
  runJobs(identity, path);
  return identity;
}

namespace {

// Appends to `out` what differs between the objects `stored` and `now`, keys prefixed by
// `prefix` ("design.lists.space"); nested objects are compared key by key.
void addDifferences(const RunIdentity& stored, const RunIdentity& now, const std::string& prefix,
                    std::string& out) {
  const auto add = [&](const std::string& key, const std::string& there, const std::string& here) {
    out += (out.empty() ? "" : "; ") + prefix + key + ": " + there + " there, " + here + " now";
  };
  for (const auto& [key, value] : now.items()) {
    if (!stored.contains(key)) {
      add(key, "absent", shown(value));
    } else if (stored[key].is_object() && value.is_object()) {
      addDifferences(stored[key], value, prefix + key + ".", out);
    } else if (stored[key] != value) {
      add(key, shown(stored[key]), shown(value));
    }
  }
  for (const auto& [key, value] : stored.items()) {
    if (!now.contains(key)) add(key, shown(value), "absent");
  }
}

}  // namespace

std::string identityDifference(const RunIdentity& stored, const RunIdentity& now) {
  std::string differences;
  addDifferences(stored, now, "", differences);
  return differences;
}

void recordRunIdentity(const Directory& dir, const RunIdentity& identity) {
  if (!readRunIdentity(dir)) writeFileAt(dir, kRunFile, identity.dump(2) + "\n");
  // Read back: a shard that started at the same moment with other options may have won.
  const std::optional<RunIdentity> stored = readRunIdentity(dir);
  const std::string difference = stored ? identityDifference(*stored, identity) : "missing";
  if (!difference.empty()) {
    throw InputError(dir.pathOf(kRunFile), 0,
                     "records a different run than this command: " + difference +
                         "; give a new directory, or the command that started it");
  }
}

}  // namespace facemote
