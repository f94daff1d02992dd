#include "commands.h"

namespace facemote::cli {
void addSynthCommand(CLI::App&) {}
}  // namespace facemote::cli
