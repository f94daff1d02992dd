#include "cli/dataset_run.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "cli/fap_sink.h"
#include "cli/output_options.h"
#include "core_cpu/content_hash.h"
#include "core_cpu/corpus.h"
#include "core_cpu/dataset_dir.h"
#include "core_cpu/error.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/ordered_ahead.h"
#include "core_cpu/sweep_plan.h"

namespace facemote::cli {

namespace fs = std::filesystem;

void addDatasetOptions(CLI::App& cmd, DatasetOptions& options) {
  cmd.add_flag("--resume", options.resume,
               "Continue the run in DIR (of either format): keep its finished jobs (checked by "
               "hash), clean what a kill left, run the rest; a DIR with no run yet just starts");
  cmd.add_option("--shard", options.shard,
                 "Run part K of N (K/N, from 0; balanced by samples) into DIR beside the other "
                 "parts, or auto: K and N from the Slurm array task or the Kubernetes Indexed Job "
                 "(with --shards); then facemote dataset finish DIR");
  cmd.add_option("--shards", options.shards, "The shard count, for --shard auto under Kubernetes");
  cmd.add_option("--progress", options.progress, "auto (on a terminal), always or never")
      ->default_str("auto");
  cmd.add_flag("--recursive", options.recursive,
               "Take .fap files at any depth below directories, keeping their relative paths");
  cmd.add_flag(
      "--skip-bad", options.skipBad,
      "Leave out clips that cannot be read, listing them on stderr (and, for --format fap, in "
      "DIR/skipped.txt)");
  addDialectOption(cmd, options.dialect);
  addFpsOption(cmd, options.fps);
  cmd.add_option("--threads", options.threads,
                 "Threads that read the clips, run the CPU backend's jobs and format, hash and "
                 "write FAP outputs: 1 to 1024, or 0 (the default) for every core; the outputs "
                 "are the same for any count")
      ->check(CLI::Range(0, 1024));
}

unsigned runThreads(const DatasetOptions& options) {
  return options.threads != 0 ? options.threads : defaultOutputThreads();
}

ClipInputs expandClips(std::span<const std::string> arguments, const std::string& output,
                       const DatasetOptions& options) {
  ClipInputs inputs;
  if (!options.recursive) {
    inputs.paths = expandClipArguments(arguments, /*offerRecursive*/ true);
    inputs.dirs = clipDirectoryNames(inputs.paths);
    return inputs;
  }
  std::vector<std::string> wanted;
  for (CorpusClip& clip : expandCorpus(arguments, output)) {
    inputs.paths.push_back(std::move(clip.path));
    wanted.push_back(std::move(clip.name));
  }
  inputs.dirs = uniqueClipNames(std::move(wanted));
  return inputs;
}

namespace {

// A clip as read, or the InputError that says why it could not be.
struct ReadClip {
  Clip clip;
  std::exception_ptr error;
};

}  // namespace

void readClips(ClipInputs& inputs, const DatasetOptions& options,
               const std::function<void(const Clip&, const std::string& path)>& check) {
  ClipInputs kept;
  const auto keep = [&](std::size_t c, ReadClip& read) {
    try {
      if (read.error) std::rethrow_exception(read.error);
      checkDialect(read.clip, options.dialect, inputs.paths[c]);
      check(read.clip, inputs.paths[c]);
      kept.clips.push_back(std::move(read.clip));
      kept.paths.push_back(std::move(inputs.paths[c]));
      kept.dirs.push_back(std::move(inputs.dirs[c]));
    } catch (const InputError& e) {
      if (!options.skipBad) throw;
      kept.skipped.emplace_back(e.what());
    }
  };
  // The files are parsed on --threads threads (16 clips of 100,000 frames took ~1.8 s on one);
  // each is checked and kept in order, one at a time, so notices and errors come as with one.
  const unsigned threads = runThreads(options);
  std::vector<ReadClip> slots(2 * std::size_t{threads});
  OrderedAhead<ReadClip>(
      inputs.paths.size(), slots, threads,
      [&](std::size_t c, ReadClip& read) {
        read.error = nullptr;
        try {
          read.clip = readClipAt(inputs.paths[c], options.fps);
        } catch (const InputError&) {
          read.error = std::current_exception();
        }
      },
      keep)
      .wait();
  if (kept.clips.empty()) {
    throw InputError("--skip-bad: every clip is bad (" + std::to_string(kept.skipped.size()) +
                     "); the first: " + kept.skipped.front());
  }
  inputs = std::move(kept);
}

std::vector<std::string> takeClips(JobPlan& plan, ClipInputs& inputs) {
  plan.paths = std::move(inputs.paths);
  plan.clipNames = std::move(inputs.dirs);
  plan.clips = std::move(inputs.clips);
  return std::move(inputs.skipped);
}

nlohmann::ordered_json outputOptions(const RunRequest& request) {
  constexpr std::array<const char*, 4> kDialects{"mpeg4", "mpeg4", "xface", "greta"};
  const DatasetOptions& options = request.dataset;
  return {{"dialect", kDialects[static_cast<std::size_t>(options.dialect)]},
          {"fps", options.fps ? nlohmann::ordered_json(*options.fps) : nullptr},
          {"masks", request.masks == MaskPolicy::kKeep ? "keep" : "widen"}};
}

RunIdentity runIdentity(const JobPlan& plan, const std::string& command, const std::string& format,
                        const nlohmann::ordered_json& design, const nlohmann::ordered_json& model,
                        const std::string& backend, const nlohmann::ordered_json& options,
                        unsigned threads) {
  std::vector<std::string> contents;
  std::vector<std::string> slots(2 * std::size_t{std::max(threads, 1u)});
  OrderedAhead<std::string>(
      plan.clips.size(), slots, threads,
      [&](std::size_t c, std::string& hash) { hash = clipContentHash(plan.clips[c]); },
      [&](std::size_t, std::string& hash) { contents.push_back(std::move(hash)); })
      .wait();
  ContentHasher jobs;
  for (const Job& job : plan.jobs) {
    const std::array<float, 4> effort{job.effort.space, job.effort.weight, job.effort.time,
                                      job.effort.flow};
    jobs.update({reinterpret_cast<const char*>(&job.clip), sizeof job.clip});
    jobs.update({reinterpret_cast<const char*>(effort.data()), sizeof effort});
  }
  return RunIdentity{
      {"command", command},        {"format", format},    {"jobs", plan.jobs.size()},
      {"job_list", jobs.hash()},   {"clips", plan.paths}, {"clip_dirs", plan.clipNames},
      {"clip_contents", contents}, {"design", design},    {"model", model},
      {"backend", backend},        {"options", options}};
}

JobRange shardJobs(const Shard& shard, const JobPlan& plan) {
  std::vector<JobGroup> groups;
  for (std::size_t job = 0; job < plan.jobs.size(); ++job) {
    const auto samples = static_cast<std::uint64_t>(jobSamples(plan, job));
    if (groups.empty() || job == 0 || plan.jobs[job].clip != plan.jobs[job - 1].clip) {
      groups.push_back({0, samples});
    }
    ++groups.back().jobs;
  }
  return shardRange(shard, groups);
}

Shard shardOf(const DatasetOptions& options) {
  if (!options.shard) {
    if (options.shards) throw InputError("--shards goes with --shard auto");
    return {};
  }
  return parseShard(*options.shard, options.shards,
                    [](const char* name) -> const char* { return std::getenv(name); });
}

bool checkDirectoryState(const std::string& dir, const DatasetOptions& options, const Shard& shard,
                         const RunIdentity& identity, const std::string& what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;  // new; checkOutputDirectory vets the path
  const Directory root = Directory::open(dir);
  const std::string manifest = manifestName(shard);
  for (const std::string& own : {manifest, std::string(kRunFile)}) {
    if (!options.resume && existsAt(root, own) && (own == manifest || shard.count == 1)) {
      throw InputError(dir, 0,
                       "already holds " + what + " (" + own +
                           "); add --resume to continue it, or give a new directory");
    }
  }
  const std::optional<std::size_t> split = shardCountIn(root);
  if (split.value_or(shard.count) != shard.count || (split && shard.count == 1) ||
      (shard.count > 1 && existsAt(root, kManifestFile))) {
    throw InputError(dir, 0,
                     "holds a run split into " + std::to_string(split.value_or(1)) +
                         " shards; this command runs " + std::to_string(shard.count));
  }
  if (const std::optional<RunIdentity> stored = readRunIdentity(root)) {
    if (const std::string difference = identityDifference(*stored, identity); !difference.empty()) {
      throw InputError(root.pathOf(kRunFile), 0,
                       "records a different run than this command: " + difference +
                           "; give a new directory, or the command that started it");
    }
  } else if (options.resume && existsAt(root, manifest)) {
    throw InputError(root.pathOf(kRunFile), 0,
                     "missing: cannot tell that the run in DIR is this command's; give a new "
                     "directory");
  }
  if (existsAt(root, kCompleteFile)) {
    if (options.resume) return true;
    throw InputError(dir, 0,
                     "already holds a complete sweep (complete.json); give a new directory");
  }
  return false;
}

PreparedRun prepareRun(const Directory& root, const DatasetOptions& options, const Shard& shard,
                       const RunIdentity& identity, const JobCatalog& catalog,
                       std::span<const std::string> skipped) {
  if (options.resume && shard.count == 1) {
    const std::vector<std::string> own{std::string(kRunFile), std::string(kCompleteFile),
                                       std::string(kSkippedFile), std::string(kProvenanceFile)};
    removeTemporariesOf(root, own);  // no other process writes them: the run is not sharded
  }
  recordRunIdentity(root, identity);
  if (!skipped.empty()) {
    std::string text;
    for (const std::string& reason : skipped) text += reason + "\n";
    writeFileAt(root, kSkippedFile, text);
  }
  PreparedRun run;
  run.manifest = manifestName(shard);
  if (options.resume) run.resumed = resumeRun(root, run.manifest, catalog);
  if (run.resumed.done.empty()) run.resumed.done.assign(catalog.jobs, false);
  for (std::size_t job = catalog.mine.begin; job < catalog.mine.end; ++job) {
    if (!run.resumed.done[job]) run.toRun.push_back(job);
  }
  return run;
}

void labelShard(RunHooks& hooks, const Shard& shard) {
  if (shard.count > 1) {
    hooks.command +=
        ": shard " + std::to_string(shard.index) + " of " + std::to_string(shard.count);
  }
}

void attachProgress(RunHooks& hooks, ProgressLine& progress) {
  hooks.progress = [&progress](std::size_t done, std::size_t, double samples) {
    progress.update(done, samples);
  };
  hooks.ended = [&progress] { progress.finish(); };
}

void reportPreparation(const std::string& label, const std::string& dir,
                       std::span<const std::string> skipped, const PreparedRun& run, bool resumed) {
  if (!skipped.empty()) {
    const std::string listed =
        dir.empty() ? "" : " (listed in " + (fs::path(dir) / kSkippedFile).string() + ")";
    std::fprintf(stderr, "%s: skipped %zu bad clip%s%s:\n", label.c_str(), skipped.size(),
                 skipped.size() == 1 ? "" : "s", listed.c_str());
    for (const std::string& reason : skipped) std::fprintf(stderr, "  %s\n", reason.c_str());
  }
  if (resumed) {
    std::fprintf(stderr,
                 "%s: resuming: %zu jobs kept, %zu listed but missing or changed, %zu leftovers "
                 "removed, %zu to run\n",
                 label.c_str(), run.resumed.kept, run.resumed.redone, run.resumed.removed,
                 run.toRun.size());
  }
}

}  // namespace facemote::cli
