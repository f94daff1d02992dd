#include "cli/suggest.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

namespace facemote::cli {

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> nearestName(std::string_view word, std::span<const std::string> names) {
  const std::size_t allowed = std::max<std::size_t>(2, word.size() / 3);
  std::optional<std::string> best;
  std::size_t bestDistance = allowed + 1;
  for (const std::string& name : names) {
    const std::size_t d = editDistance(word, name);
    if (d < bestDistance) std::tie(best, bestDistance) = std::pair{name, d};
  }
  return best;
}

namespace {

std::vector<std::string> commandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

std::string joined(std::span<const std::string> names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::vector<std::string> optionNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

// The subcommand that was parsed (the one whose options apply), or `app` itself.
const CLI::App& parsedCommand(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands())
    if (sub->parsed()) return *sub;
  return app;
}

}  // namespace

std::optional<std::string> unknownCommandMessage(const CLI::App& app, std::string_view first) {
  if (first.empty() || first.front() == '-') return std::nullopt;
  const std::vector<std::string> names = commandNames(app);
  if (std::find(names.begin(), names.end(), first) != names.end()) return std::nullopt;
  std::string message = "unknown command '" + std::string(first) + "'";
  if (const auto near = nearestName(first, names)) message += "; did you mean '" + *near + "'?";
  return message + "\ncommands: " + joined(names) + " (`facemote --help` says what each does)";
}

std::string unknownArgumentsMessage(const CLI::App& app) {
  const CLI::App& command = parsedCommand(app);
  const std::string prefix = &command == &app ? "facemote" : "facemote " + command.get_name();
  const std::vector<std::string> options = optionNames(command);
  std::string message;
  bool afterUnknownOption = false;  // a word right after one is most likely its value
  for (const std::string& extra : app.remaining(true)) {
    const bool option = extra.size() >= 2 && extra.front() == '-';
    if (!option && !std::exchange(afterUnknownOption, false))
      message += prefix + ": unexpected argument '" + extra + "'\n";
    if (!option) continue;
    afterUnknownOption = extra.find('=') == std::string::npos;
    const std::string name = extra.substr(0, extra.find('='));
    message += prefix + ": unknown option '" + name + "'";
    if (const auto near = nearestName(name, options)) message += "; did you mean '" + *near + "'?";
    message += "\n";
  }
  return message + "the options are listed by `" + prefix + " --help`";
}

}  // namespace facemote::cli
