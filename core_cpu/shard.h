#pragma once
// Shards: the K-th of N disjoint, deterministic parts of a run's jobs, balanced by samples (a
// job's frames times its channels), so machines given clips of different lengths finish
// together (docs/sweep.md, "Shards").
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>

namespace facemote {

// The most shards one run may be split into.
inline constexpr std::size_t kMaxShards = 65'536;

struct Shard {
  std::size_t index = 0;  // K, from 0
  std::size_t count = 1;  // N
  bool operator==(const Shard&) const = default;
};

// Reads an environment variable; nullptr when unset (std::getenv, or a test's table).
using EnvLookup = std::function<const char*(const char*)>;

// `--shard K/N` (0 <= K < N <= kMaxShards) or `--shard auto`: a Slurm array task
// (SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT, or with SLURM_ARRAY_TASK_MIN and _MAX; the
// array must be contiguous) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX, with `shards`,
// the --shards option). `shards`, when given, must agree with K/N or the array's size. Throws
// InputError naming the option or the variable and what was expected.
Shard parseShard(std::string_view text, std::optional<std::size_t> shards, const EnvLookup& env);

// Jobs that share a length: `jobs` consecutive jobs of `samplesPerJob` samples each (a clip's
// jobs, in a clip-major job list).
struct JobGroup {
  std::size_t jobs = 0;
  std::uint64_t samplesPerJob = 0;
};

// A half-open range of job indices.
struct JobRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  bool contains(std::size_t job) const { return job >= begin && job < end; }
  std::size_t size() const { return end - begin; }
};

// The shard's contiguous range of the job list that `groups` describes, in order. Shard K
// starts at the first job whose samples before it reach K/N of the total, so the ranges of
// K = 0..N-1 are disjoint, cover every job, and each holds its share of the samples give or
// take one job's.
JobRange shardRange(const Shard& shard, std::span<const JobGroup> groups);

}  // namespace facemote
