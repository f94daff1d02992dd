// facemote: FacEMOTE Effort modifiers (Byun & Badler, SCA 2002) for MPEG-4 FAP streams.
// Exit codes: 0 success, 1 internal or device failure, 2 bad input or usage.
#include <cstdio>
#include <exception>

#include "cli/provenance.h"
#include "commands.h"
#include "error.h"

int main(int argc, char** argv) {
  facemote::cli::recordCommandLine(argc, argv);
  CLI::App app{"facemote: apply the FacEMOTE Effort modifiers to MPEG-4 FAP animation streams"};
  app.require_subcommand(1);
  facemote::cli::addInfoCommand(app);
  facemote::cli::addSynthCommand(app);
  facemote::cli::addPlotCommand(app);
  facemote::cli::addDevicesCommand(app);
  facemote::cli::addApplyCommand(app);
  facemote::cli::addRangesCommand(app);
  facemote::cli::addSweepCommand(app);
  facemote::cli::addAugmentCommand(app);
  facemote::cli::addPreviewCommand(app);
  facemote::cli::addDatasetCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const facemote::InputError& e) {
    std::fprintf(stderr, "facemote: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facemote: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
