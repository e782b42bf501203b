#pragma once
// What CLI11 reports late or not at all, checked before it parses: a mistyped subcommand
// ("glassfuse proces" said "A subcommand is required") and an unknown option (reported only after
// every required option was given). Both get the nearest known name as a suggestion.
#include <CLI/CLI.hpp>

#include <string>

namespace glassfuse::cli {

// Empty when argv's subcommands and options are all known to `app`; else the error to print
// ("glassfuse: unknown command 'proces'; did you mean 'process'?").
std::string usage_error(CLI::App& app, int argc, const char* const* argv);

}  // namespace glassfuse::cli
