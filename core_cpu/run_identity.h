#pragma once
// DIR/run.json: the facts that decide a run's outputs (its jobs, inputs' content, model,
// backend), written when the run starts, so that a resume, another shard or
// `dataset finish` can tell it is the same run (docs/sweep.md, "Resume").
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core_cpu/directory.h"

namespace facemote {

// A JSON object of named fields; "jobs" (the run's job count) is required: `dataset finish`
// reads it. The shard count is not in it (each shard's manifest is named with it), so a
// sharded run's directory ends bitwise the same as a one-machine run's.
using RunIdentity = nlohmann::ordered_json;

// The largest run.json read back.
inline constexpr std::size_t kMaxRunFile = 64u << 20;

// DIR/run.json, or nullopt when there is none. Throws InputError naming the file when it is
// a link, too large, not a JSON object, or lacks "jobs".
std::optional<RunIdentity> readRunIdentity(const Directory& dir);

// "" when the two are the same run; else what differs, field by field, into nested objects
// ("backend: \"vulkan\" there, \"cpu\" now; design.lists.time: \"-1:1:6\" there, null now").
std::string identityDifference(const RunIdentity& stored, const RunIdentity& now);

// Writes `identity` to DIR/run.json when there is none (atomically; shards starting together
// all write the same bytes); otherwise refuses, with InputError naming the file and what
// differs, a run.json that is not `identity`.
void recordRunIdentity(const Directory& dir, const RunIdentity& identity);

// The run's job count as run.json holds it; throws InputError naming `path`.
std::size_t runJobs(const RunIdentity& identity, const std::string& path);

}  // namespace facemote
