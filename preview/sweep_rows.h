#pragma once
// Rows from a sweep (or augment) directory: the jobs its manifest.jsonl lists (docs/sweep.md),
// picked by index or by parameter values, each input clip first.
#include <optional>
#include <string>
#include <vector>

#include "core_cpu/effort.h"
#include "preview/preview_rows.h"

namespace facemote::preview {

// A row to read: a FAP file and how to label it.
struct RowSource {
  std::string path;
  std::string label;
  std::optional<Effort> effort;  // a job's parameters (shown under the label); none for a clip
};

// The rows of `dir`'s manifest: `jobs` ("0,5,9") in that order, or the jobs matching `where`
// ("time=-1,flow=0") in job order, or every job; each distinct input clip among them comes
// first. Throws InputError naming the manifest line, an unknown job, a condition that matches
// nothing, or more than kMaxRows rows.
std::vector<RowSource> sweepRows(const std::string& dir, const std::optional<std::string>& jobs,
                                 const std::optional<std::string>& where);

}  // namespace facemote::preview
