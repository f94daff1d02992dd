#include "core_cpu/shard.h"

#include <charconv>
#include <string>

#include "core_cpu/error.h"

namespace facemote {
namespace {

// A decimal integer in [0, limit], the whole of `text`; nullopt otherwise.
std::optional<std::size_t> parseIntegerUpTo(std::string_view text, std::size_t limit) {
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value > limit) {
    return std::nullopt;
  }
  return value;
}

// The variable's value as an integer in [0, kMaxShards]; nullopt when unset.
std::optional<std::size_t> envCount(const EnvLookup& env, const char* name) {
  const char* value = env(name);
  if (value == nullptr) return std::nullopt;
  const std::optional<std::size_t> count = parseIntegerUpTo(value, kMaxShards);
  if (!count) {
    throw InputError(std::string("--shard auto: ") + name + "='" + value +
                     "': expected an integer from 0 to " + std::to_string(kMaxShards));
  }
  return count;
}

Shard checked(Shard shard, std::optional<std::size_t> shards, const std::string& from) {
  if (shard.count == 0 || shard.count > kMaxShards) {
    throw InputError(from + ": the shard count must be from 1 to " + std::to_string(kMaxShards));
  }
  if (shard.index >= shard.count) {
    throw InputError(from + ": shard " + std::to_string(shard.index) + " of " +
                     std::to_string(shard.count) + " does not exist (shards count from 0)");
  }
  if (shards && *shards != shard.count) {
    throw InputError(from + " gives " + std::to_string(shard.count) + " shards, --shards " +
                     std::to_string(*shards));
  }
  return shard;
}

Shard slurmShard(std::size_t id, std::optional<std::size_t> shards, const EnvLookup& env) {
  const std::optional<std::size_t> step = envCount(env, "SLURM_ARRAY_TASK_STEP");
  if (step && *step != 1) {
    throw InputError("--shard auto: SLURM_ARRAY_TASK_STEP is " + std::to_string(*step) +
                     "; the array must be contiguous (--array=0-3, not 0-6:2)");
  }
  const std::size_t min = envCount(env, "SLURM_ARRAY_TASK_MIN").value_or(0);
  std::optional<std::size_t> count = envCount(env, "SLURM_ARRAY_TASK_COUNT");
  if (const auto max = envCount(env, "SLURM_ARRAY_TASK_MAX"); !count && max && *max >= min) {
    count = *max - min + 1;
  }
  if (!count) {
    throw InputError(
        "--shard auto: SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor "
        "SLURM_ARRAY_TASK_MIN and _MAX are");
  }
  if (id < min) throw InputError("--shard auto: SLURM_ARRAY_TASK_ID is below SLURM_ARRAY_TASK_MIN");
  return checked({id - min, *count}, shards, "--shard auto (Slurm array)");
}

}  // namespace

Shard parseShard(std::string_view text, std::optional<std::size_t> shards, const EnvLookup& env) {
  if (shards && (*shards == 0 || *shards > kMaxShards)) {
    throw InputError("--shards: expected a count from 1 to " + std::to_string(kMaxShards));
  }
  if (text != "auto") {
    const std::size_t slash = text.find('/');
    const auto k = parseIntegerUpTo(text.substr(0, slash), kMaxShards);
    const auto n = slash == std::string_view::npos
                       ? std::nullopt
                       : parseIntegerUpTo(text.substr(slash + 1), kMaxShards);
    if (!k || !n) {
      throw InputError("--shard: expected K/N (shard K of N, from 0) or auto, got '" +
                       std::string(text) + "'");
    }
    return checked({*k, *n}, shards, "--shard " + std::string(text));
  }
  if (const auto id = envCount(env, "SLURM_ARRAY_TASK_ID")) return slurmShard(*id, shards, env);
  if (const auto index = envCount(env, "JOB_COMPLETION_INDEX")) {
    if (!shards) {
      throw InputError(
          "--shard auto: JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) needs --shards N, the "
          "Job's completions");
    }
    return checked({*index, *shards}, shards, "--shard auto (JOB_COMPLETION_INDEX)");
  }
  throw InputError(
      "--shard auto: neither SLURM_ARRAY_TASK_ID (a Slurm array job) nor JOB_COMPLETION_INDEX (a "
      "Kubernetes Indexed Job) is set; give --shard K/N");
}

JobRange shardRange(const Shard& shard, std::span<const JobGroup> groups) {
  __extension__ using Wide = unsigned __int128;  // samples x shards overflows 64 bits
  Wide total = 0;
  std::size_t jobs = 0;
  for (const JobGroup& g : groups) {
    total += static_cast<Wide>(g.jobs) * g.samplesPerJob;
    jobs += g.jobs;
  }
  // The first job whose samples before it, times N, reach total times K.
  const auto start = [&](std::size_t k) -> std::size_t {
    if (k == 0) return 0;
    if (k >= shard.count) return jobs;
    const Wide target = total * k;
    Wide before = 0;
    std::size_t first = 0;
    for (const JobGroup& g : groups) {
      const Wide groupSamples = static_cast<Wide>(g.jobs) * g.samplesPerJob;
      if ((before + groupSamples) * shard.count >= target && g.samplesPerJob > 0) {
        const Wide need = target - std::min(target, before * shard.count);
        const Wide perJob = static_cast<Wide>(g.samplesPerJob) * shard.count;
        return first + static_cast<std::size_t>((need + perJob - 1) / perJob);
      }
      before += groupSamples;
      first += g.jobs;
    }
    return jobs;
  };
  return {start(shard.index), start(shard.index + 1)};
}

}  // namespace facemote
