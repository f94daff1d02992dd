#pragma once
// What the shared CLI options choose: the backend (`--backend NAME`; adding one is a line in
// backend_choice.cpp) and the model (`--tables DIR --ranges FILE --caricature K`).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "batch.h"

namespace facemote::cli {

// Names makeBackend accepts, in the order `--help` lists them.
std::vector<std::string> backendNames();
// The backend called `name`; throws InputError listing the known names otherwise.
std::unique_ptr<Backend> makeBackend(const std::string& name);
// Tables from `tablesDir` (the defaults if empty), ranges from `rangesFile` (none if empty) with
// the caricature factor (1 if absent). Throws InputError for bad files, a caricature below 1, or
// a caricature without ranges.
Model modelFromOptions(const std::string& tablesDir, const std::string& rangesFile,
                       std::optional<double> caricature);

}  // namespace facemote::cli
