#pragma once
// A small command-line option reader for the subcommands: positional
// arguments, "--flag", "--key value" and "--key=value"; "-o FILE" is
// "--output FILE" for the commands that have --output. The options a command
// accepts are those of its CommandSpec (cli/command_specs.h), the same table
// its --help prints; asking for an option the spec does not declare is a
// std::logic_error (a bug: the help would not name it).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli/command_specs.h"
#include "cli/commands.h"

namespace vsdm::cli {

class Options {
 public:
  /// Parses args by the options spec declares. UsageError for an unknown
  /// option, a flag given a value, or a value missing.
  Options(const Args& args, const CommandSpec& spec);

  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& key) const;
  /// Every value given for key, in order.
  std::vector<std::string> values(const std::string& key) const;
  std::optional<std::string> value(const std::string& key) const;  ///< the last one
  std::int64_t int_value(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  double double_value(const std::string& key, double fallback, double lo, double hi) const;

 private:
  /// The declared option key; std::logic_error when it is not declared, or
  /// declared as the other kind (flag / value).
  void check_declared(const std::string& key, bool flag) const;

  const CommandSpec* spec_;
  std::vector<std::string> positional_;
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> flags_;
};

/// The files a mesh path names: itself, or both files of a TetGen pair.
/// UsageError for an unknown extension.
std::vector<std::string> mesh_files(const std::string& path);

/// "12,51" -> {12, 51}; UsageError for anything else.
std::vector<std::int32_t> parse_label_list(const std::string& option, const std::string& text);

}  // namespace vsdm::cli
