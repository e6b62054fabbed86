#include "harness/cli_spelling.h"

#include <string_view>
#include <vector>

#include "common/nearest_name.h"

namespace gibench {

namespace {

std::vector<std::string> long_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::Option* option : app.get_options())
    for (const std::string& name : option->get_lnames()) out.push_back("--" + name);
  return out;
}

}  // namespace

std::optional<std::string> misspelling_error(const CLI::App& app, int argc,
                                             const char* const* argv) {
  const auto every = [](const CLI::App*) { return true; };
  const std::vector<const CLI::App*> subcommands = app.get_subcommands(every);
  std::vector<std::string> commands;
  for (const CLI::App* sub : subcommands) commands.push_back(sub->get_name());
  const CLI::App* command = nullptr;
  int first_option = 1;
  if (argc > 1 && argv[1][0] != '-') {
    const std::string name = argv[1];
    for (const CLI::App* sub : subcommands)
      if (sub->get_name() == name) command = sub;
    if (command == nullptr) {
      std::string list;
      for (const std::string& c : commands) list += (list.empty() ? "" : ", ") + c;
      return "unknown command '" + name + "'" + did_you_mean(name, commands) +
             "; the commands are " + list + " (gibench --help)";
    }
    first_option = 2;
  }
  const CLI::App& scope = command ? *command : app;
  const std::vector<std::string> known = long_names(scope);
  for (int i = first_option; i < argc; ++i) {
    const std::string_view token = argv[i];
    if (token == "--") break;
    if (token.size() < 3 || token.substr(0, 2) != "--") continue;
    const std::string name(token.substr(0, token.find('=')));
    bool found = false;
    for (const std::string& k : known) found = found || k == name;
    if (!found)
      return (command ? "gibench " + command->get_name() + ": " : std::string()) +
             "unknown option '" + name + "'" + did_you_mean(name, known) + " (" +
             (command ? "gibench " + command->get_name() + " --help" : "gibench --help") + ")";
  }
  return std::nullopt;
}

}  // namespace gibench
