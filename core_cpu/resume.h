#pragma once
// --resume: what a killed run left in its directory, checked and cleaned, so that only the jobs
// not finished run again and the directory ends as an uninterrupted run leaves it
// (docs/sweep.md, "Resume").
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core_cpu/directory.h"
#include "core_cpu/shard.h"

namespace facemote {

// What the plan says about each job, for checking a manifest against it.
struct JobCatalog {
  std::size_t jobs = 0;  // in the whole run, all shards
  JobRange mine;         // the jobs this shard runs
  // The job's output, relative to DIR ("beg/s+0.00_w+0.00_t+0.00_f+0.00.fap").
  std::function<std::string(std::size_t job)> output;
  // The exact manifest line the run writes for the job when its output has `hash`.
  std::function<std::string(std::size_t job, const std::string& hash)> line;
  // Whether the job's output holds `hash`, when the outputs are not one file each (a NumPy
  // dataset's slices of one array): then no output file is hashed or removed. Empty: each job's
  // output is the file `output` names.
  std::function<bool(std::size_t job, const std::string& hash)> holds;
};

struct ResumeState {
  std::vector<bool> done;    // per job of the run: listed, and its output's hash holds
  std::size_t kept = 0;      // jobs kept
  std::size_t redone = 0;    // listed, but the output is missing or changed: they run again
  bool droppedTail = false;  // the manifest's last line was cut by a kill
  std::size_t removed = 0;   // temporaries and unlisted outputs removed
};

// Removes the temporaries (".NAME.tmp-...") of the files `names` in `dir` that a killed writer
// left; returns how many. Only for files no other process is writing now.
std::size_t removeTemporariesOf(const Directory& dir, std::span<const std::string> names);

// Reads the manifest `name` in `root` (absent: nothing done; its temporaries are removed), keeps
// the lines whose outputs still have their hashes, and rewrites the manifest to just those
// (atomically). Then (outputs one file each) removes, in each directory that holds this shard's
// unfinished outputs, those outputs and their temporaries (".NAME.tmp-PID-N"), and nothing else:
// other shards may be writing beside them. Throws InputError("MANIFEST:LINE: ...") for a line
// this run would not have written (another run's, or edited), a job listed twice, or a job of
// another shard.
ResumeState resumeRun(const Directory& root, const std::string& name, const JobCatalog& catalog);

}  // namespace facemote
