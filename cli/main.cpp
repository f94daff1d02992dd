// facemote: FacEMOTE Effort modifiers (Byun & Badler, SCA 2002) for MPEG-4 FAP streams.
// Exit codes: 0 success, 1 internal or device failure, 2 bad input or usage.
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "cli/suggest.h"
#include "core_cpu/error.h"

namespace {

void addCommands(CLI::App& app) {
  facemote::cli::addInfoCommand(app);
  facemote::cli::addSynthCommand(app);
  facemote::cli::addPlotCommand(app);
  facemote::cli::addDevicesCommand(app);
  facemote::cli::addApplyCommand(app);
  facemote::cli::addRangesCommand(app);
  facemote::cli::addSweepCommand(app);
  facemote::cli::addPreviewCommand(app);
  facemote::cli::addCompareCommand(app);
  facemote::cli::addConformCommand(app);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"facemote: apply the FacEMOTE Effort modifiers to MPEG-4 FAP animation streams"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "facemote " FACEMOTE_VERSION " (commit " FACEMOTE_COMMIT ")");
  addCommands(app);
  if (argc > 1) {
    if (const auto message = facemote::cli::unknownCommandMessage(app, argv[1])) {
      std::fprintf(stderr, "facemote: %s\n", message->c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const facemote::cli::ClipsDiffer&) {
    return 1;  // compare's report is printed; the clips differ
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError&) {
    std::fprintf(stderr, "%s\n", facemote::cli::unknownArgumentsMessage(app).c_str());
    return 2;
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
