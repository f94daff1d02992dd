#pragma once
// Each subcommand of `facemote` lives in its own cmd_<name>.cpp and registers itself here.
#include <CLI/CLI.hpp>

namespace facemote::cli {

void addInfoCommand(CLI::App& app);
void addSynthCommand(CLI::App& app);
void addPlotCommand(CLI::App& app);
void addDevicesCommand(CLI::App& app);
void addApplyCommand(CLI::App& app);
void addRangesCommand(CLI::App& app);
void addSweepCommand(CLI::App& app);
void addAugmentCommand(CLI::App& app);
void addPreviewCommand(CLI::App& app);
void addCompareCommand(CLI::App& app);
void addConformCommand(CLI::App& app);

// Ends `facemote compare` with exit 1 once its report is printed: the clips differ.
struct ClipsDiffer {};
void addDatasetCommand(CLI::App& app);

}  // namespace facemote::cli
