#include "usage_check.hpp"

#include <cstdlib>
#include <vector>

#include "glassfuse/nearest_name.hpp"

namespace glassfuse::cli {

namespace {

// "-0.5" or "-3" is a value, not an option.
bool is_number(const std::string& token) {
  char* end = nullptr;
  std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

std::vector<std::string> option_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* opt : command.get_options()) {
    for (const auto& l : opt->get_lnames()) names.push_back("--" + l);
    for (const auto& s : opt->get_snames()) names.push_back("-" + s);
  }
  return names;
}

std::string command_path(const CLI::App* command) {
  std::string path;
  for (const CLI::App* c = command; c != nullptr; c = c->get_parent()) {
    path = c->get_parent() == nullptr ? "glassfuse" + path : " " + c->get_name() + path;
  }
  return path;
}

}  // namespace

std::string usage_error(CLI::App& app, int argc, const char* const* argv) {
  CLI::App* command = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (token == "--") break;  // the rest is positional
    if (token.size() > 1 && token[0] == '-' && !is_number(token)) {
      const std::string name = token.substr(0, token.find('='));
      // Short flags given together ("-hv") are CLI11's to check.
      if (name[1] != '-' && name.size() > 2) continue;
      const CLI::Option* opt = command->get_option_no_throw(name);
      if (opt == nullptr) {
        return command_path(command) + ": unknown option " + name + did_you_mean(name, option_names(*command)) +
               " (" + command_path(command) + " --help lists them)";
      }
      if (opt->get_expected_min() > 0 && name.size() == token.size()) ++i;  // its value follows
      continue;
    }
    const auto subcommands = command->get_subcommands([](CLI::App* c) { return !c->get_name().empty(); });
    if (subcommands.empty()) continue;  // a positional argument
    CLI::App* next = nullptr;
    for (CLI::App* c : subcommands) {
      if (c->check_name(token)) next = c;
    }
    if (next != nullptr) {
      command = next;
      continue;
    }
    if (command->get_require_subcommand_min() > 0) {
      std::vector<std::string> names;
      for (const CLI::App* c : subcommands) names.push_back(c->get_name());
      return command_path(command) + ": unknown command '" + token + "'" + did_you_mean(token, names) + " (" +
             command_path(command) + " --help lists them)";
    }
  }
  return "";
}

}  // namespace glassfuse::cli
