#pragma once
// The files a run keeps in its output directory besides the outputs (docs/sweep.md, "Resume"
// and "Shards"), read and written by name from the directory's descriptor, never through a link.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "core_cpu/directory.h"
#include "core_cpu/shard.h"

namespace facemote {

// The manifest of an unsharded run, and of a sharded one once finished.
inline constexpr std::string_view kManifestFile = "manifest.jsonl";
// What the run runs (its identity), written when it starts.
inline constexpr std::string_view kRunFile = "run.json";
// Written last, when every job is listed and every hash holds.
inline constexpr std::string_view kCompleteFile = "complete.json";
// The clips --skip-bad left out, one "FILE:LINE: reason" a line.
inline constexpr std::string_view kSkippedFile = "skipped.txt";
// A FAP run's provenance (build, backend, device, command line), written by every shard alike.
inline constexpr std::string_view kProvenanceFile = "provenance.json";

// "manifest.jsonl" for a run of one shard, "manifest.K-of-N.jsonl" for shard K of N > 1: each
// shard appends only to its own, so shards on many machines share one directory.
std::string manifestName(const Shard& shard);

// The shard count N of the "manifest.K-of-N.jsonl" files in `dir`, or nullopt when there are
// none. Throws InputError when they name two different counts (two splits of one run).
std::optional<std::size_t> shardCountIn(const Directory& dir);

// Marks the run in `dir` complete: writes complete.json (the same bytes whichever way the run
// was made, so a sharded run ends bitwise the same as a one-machine run).
void markComplete(const Directory& dir, std::size_t jobs);

// Calls `each` with every name in `dir` but "." and "..", in the order the system lists them.
// Throws IoError when it cannot be listed.
void forEachName(const Directory& dir, const std::function<void(const std::string&)>& each);

// Whether `name` exists in `dir` (a link counts: it is not followed).
bool existsAt(const Directory& dir, std::string_view name);
// The content of the regular file `name` in `dir`, or nullopt when there is none. Throws
// InputError when it is a link or not a regular file, or larger than `limit` bytes; IoError
// when it cannot be read.
std::optional<std::string> readFileAt(const Directory& dir, std::string_view name,
                                      std::size_t limit);
// Replaces `name` in `dir` with `content` atomically and durably (writeFileAtomic's rules).
void writeFileAt(const Directory& dir, std::string_view name, std::string_view content);
// Removes `name` from `dir` if it is there and not a directory; returns whether it removed it.
bool removeFileAt(const Directory& dir, std::string_view name);

}  // namespace facemote
