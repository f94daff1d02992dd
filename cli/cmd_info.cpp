#include "commands.h"

namespace facemote::cli {
void addInfoCommand(CLI::App&) {}
}  // namespace facemote::cli
