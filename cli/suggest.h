#pragma once
// What `facemote` says for a command or option it does not know: the names that exist and the
// nearest one ("did you mean 'sweep'?"), by edit distance.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace facemote::cli {

// Levenshtein distance: insertions, deletions and substitutions of one character each.
std::size_t editDistance(std::string_view a, std::string_view b);
// The name in `names` nearest to `word`, if it is within a third of the word's length (at least
// 2 edits), so that a typo finds its name and an unrelated word finds none.
std::optional<std::string> nearestName(std::string_view word, std::span<const std::string> names);
// The message for the first argument of argv that names no subcommand of `app`, or nullopt when
// it names one (or is an option: CLI11 handles those).
std::optional<std::string> unknownCommandMessage(const CLI::App& app, std::string_view first);
// The message for the arguments CLI11 found no use for, on `app` or the subcommand it parsed:
// each unknown option with its nearest, and where the options are listed.
std::string unknownArgumentsMessage(const CLI::App& app);

}  // namespace facemote::cli
