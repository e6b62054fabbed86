// "Did you mean ...?" for the command line: an unknown subcommand or a misspelt `--option`
// is named with the nearest known spelling (common/nearest_name.h), as settings and scene
// keys are, instead of CLI11's generic "A subcommand is required".
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace gibench {

// The error for argv against `app`'s subcommands and their long options, or nothing when
// every subcommand and `--name` is known (values, short options and everything after "--"
// are left to CLI11). Call before app.parse.
std::optional<std::string> misspelling_error(const CLI::App& app, int argc,
                                             const char* const* argv);

}  // namespace gibench
