#pragma once
// The backends `--backend NAME` can choose. Adding one is a line in backend_choice.cpp.
#include <memory>
#include <string>
#include <vector>

#include "batch.h"

namespace facemote::cli {

// Names makeBackend accepts, in the order `--help` lists them.
std::vector<std::string> backendNames();
// The backend called `name`; throws InputError listing the known names otherwise.
std::unique_ptr<Backend> makeBackend(const std::string& name);

}  // namespace facemote::cli
