#pragma once
// What made a run's outputs, for dataset.json and the FAP format's provenance.json
// (docs/datasets.md, "Provenance"): facemote's version and commit, the full command line, the
// backend with its device and driver, and content hashes of the model's tables and ranges.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/backend_choice.h"

namespace facemote::cli {

// Records argv for commandLine(); main calls it first.
void recordCommandLine(int argc, char** argv);
// The arguments facemote was started with, argv[0] included.
const std::vector<std::string>& commandLine();

// {"facemote": {"version", "commit"}, "command_line": [...] (without --resume, --shard, --shards
// and --progress, which do not change the outputs), "backend": {"name", "device",
// "driver"}, "model": {"tables": {"source", "hashes"}, "ranges": null or {"file", "hash"},
// "caricature"}}. Reads the model's files again to hash them (they were read to build the model;
// a change between the two reads is a race the user made).
nlohmann::ordered_json provenance(const Backend& backend, const ModelOptions& model);

}  // namespace facemote::cli
