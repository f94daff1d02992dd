#include "backend_choice.h"

#include <functional>
#include <utility>

#include "error.h"

namespace facemote::cli {
namespace {

using Factory = std::function<std::unique_ptr<Backend>()>;

const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> kFactories{
      {"cpu", [] { return std::make_unique<CpuBackend>(); }},
  };
  return kFactories;
}

}  // namespace

std::vector<std::string> backendNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories()) names.push_back(name);
  return names;
}

std::unique_ptr<Backend> makeBackend(const std::string& name) {
  std::string known;
  for (const auto& [candidate, factory] : factories()) {
    if (candidate == name) return factory();
    known += (known.empty() ? "" : ", ") + candidate;
  }
  throw InputError("unknown backend '" + name + "'; expected one of: " + known);
}

Model modelFromOptions(const std::string& tablesDir, const std::string& rangesFile,
                       std::optional<double> caricature) {
  Model model{tablesDir.empty() ? defaultTables() : loadTables(tablesDir), std::nullopt};
  if (caricature && rangesFile.empty()) {
    throw InputError("--caricature needs --ranges (it scales the model's movement ranges)");
  }
  if (!rangesFile.empty()) {
    model.ranges = loadRanges(rangesFile);
    model.ranges->caricature = caricature.value_or(1.0);
    validateCaricature(model.ranges->caricature);
  }
  return model;
}

}  // namespace facemote::cli
