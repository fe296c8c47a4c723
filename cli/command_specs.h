#pragma once
// What each vsdm command accepts, declared once: its synopsis, a summary for
// `vsdm --help`, a description, and its options. The option parser
// (cli/options.h) accepts exactly these options, `vsdm COMMAND --help` (or
// -h) prints them, and tests/cli/command_specs.cpp runs every command's help
// against this same table, so the help cannot drift from the parser.
//
// A new command plugs in with its entry in command_specs() (command_specs.cpp),
// `const Options o(args, command_spec("name"));` in its run function, and its
// line in the dispatch table of cli/main.cpp; main refuses to start when the
// table and the specs disagree.
//
// This file depends on nothing else of vsdm (the tests compile it alone).

#include <string>
#include <string_view>
#include <vector>

namespace vsdm::cli {

struct OptionSpec {
  const char* name;   ///< without the leading "--"; "output" also answers to -o
  const char* value;  ///< the value's placeholder ("FILE", "N"); nullptr for a flag
  const char* help;   ///< one line, with the default
};

struct CommandSpec {
  const char* name;         ///< "check"
  const char* synopsis;     ///< what follows "vsdm <name> ": "MESH [options]"
  const char* summary;      ///< one line for `vsdm --help`
  const char* description;  ///< a paragraph for `vsdm <name> --help`
  std::vector<OptionSpec> options;

  /// The option named key, or nullptr.
  const OptionSpec* option(std::string_view key) const;
};

/// Every command, in the order `vsdm --help` lists them.
const std::vector<CommandSpec>& command_specs();

/// The spec of a command; nullptr when there is none.
const CommandSpec* find_command_spec(std::string_view name);

/// The spec of a command that must exist (std::logic_error otherwise).
const CommandSpec& command_spec(std::string_view name);

/// `vsdm <name> --help`: usage, description, options, exit status.
std::string command_help(const CommandSpec& spec);

/// `vsdm --help`: every command with its synopsis and summary.
std::string overview_help();

/// True when the arguments ask for help: --help or -h anywhere.
bool wants_help(const std::vector<std::string>& args);

}  // namespace vsdm::cli
