// vsdm: certified volumetric mapping of organ meshes. A thin layer over the
// libraries: parse the command line, dispatch, map errors to exit codes.
#include <cstdio>
#include <exception>
#include <string>

#include "cli/command_specs.h"
#include "cli/commands.h"
#include "vsdm_version.h"

namespace {

using vsdm::cli::Args;

struct Command {
  const char* name;
  int (*run)(const Args&);
};

// The dispatch table. Each command's usage and options are declared in
// cli/command_specs.cpp under the same name.
constexpr Command kCommands[] = {
    {"check", vsdm::cli::run_check},           {"convert", vsdm::cli::run_convert},
    {"generate", vsdm::cli::run_generate},     {"untangle", vsdm::cli::run_untangle},
    {"mesh-image", vsdm::cli::run_mesh_image}, {"phantom", vsdm::cli::run_phantom},
    {"split-chords", vsdm::cli::run_split_chords}, {"prepare", vsdm::cli::run_prepare},
    {"demo", vsdm::cli::run_demo},
    {"map-surface", vsdm::cli::run_map_surface}, {"map", vsdm::cli::run_map},
};

// The table and the specs name the same commands; otherwise a command would
// run without help, or help would name a command that does not run.
std::string table_mismatch() {
  for (const Command& c : kCommands)
    if (!vsdm::cli::find_command_spec(c.name)) return std::string("command '") + c.name + "' has no usage in cli/command_specs.cpp";
  for (const vsdm::cli::CommandSpec& s : vsdm::cli::command_specs()) {
    bool found = false;
    for (const Command& c : kCommands) found = found || std::string(c.name) == s.name;
    if (!found) return std::string("usage of '") + s.name + "' declared, but no such command in cli/main.cpp";
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vsdm::cli;
  if (const std::string bad = table_mismatch(); !bad.empty()) {
    std::fprintf(stderr, "vsdm: internal error: %s\n", bad.c_str());
    return kInternal;
  }
  if (argc < 2) {
    std::fputs(overview_help().c_str(), stderr);
    return kUsage;
  }
  const std::string cmd = argv[1];
  const Args args(argv + 2, argv + argc);
  if (cmd == "help" || cmd == "--help" || cmd == "-h") {
    // `vsdm help map` is `vsdm map --help`.
    const CommandSpec* spec = args.empty() ? nullptr : find_command_spec(args.front());
    std::fputs(spec ? command_help(*spec).c_str() : overview_help().c_str(), stdout);
    return kOk;
  }
  if (cmd == "version" || cmd == "--version") {
    std::printf("vsdm %s\n", VSDM_VERSION_STRING);
    return kOk;
  }
  const Command* command = nullptr;
  for (const Command& c : kCommands)
    if (cmd == c.name) command = &c;
  if (!command) {
    std::fprintf(stderr, "vsdm: unknown command '%s'\n\n%s", cmd.c_str(), overview_help().c_str());
    return kUsage;
  }
  const CommandSpec& spec = command_spec(cmd);
  if (wants_help(args)) {
    std::fputs(command_help(spec).c_str(), stdout);
    return kOk;
  }
  try {
    return command->run(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "vsdm %s: %s\nusage: vsdm %s %s\n(vsdm %s --help lists the options)\n", cmd.c_str(),
                 e.message.c_str(), cmd.c_str(), spec.synopsis, cmd.c_str());
    return kUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsdm %s: internal error: %s\n", cmd.c_str(), e.what());
    return kInternal;
  }
}
