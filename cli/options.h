#pragma once
// A small command-line option reader for the subcommands: positional
// arguments, "--flag", "--key value" and "--key=value"; "-o FILE" is
// "--output FILE" for the commands that have --output.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"

namespace vsdm::cli {

class Options {
 public:
  /// value_keys: the options that take a value; flag_keys: those that don't.
  Options(const Args& args, const std::vector<std::string>& value_keys,
          const std::vector<std::string>& flag_keys);

  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& key) const;
  /// Every value given for key, in order.
  std::vector<std::string> values(const std::string& key) const;
  std::optional<std::string> value(const std::string& key) const;  ///< the last one
  std::int64_t int_value(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  double double_value(const std::string& key, double fallback, double lo, double hi) const;

 private:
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
