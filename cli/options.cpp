#include "cli/options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "io/common/double_format.h"
#include "io/mesh/mesh_io.h"
#include "io/common/parse_error.h"
#include "io/mesh/tetgen_reader.h"

namespace vsdm::cli {

Options::Options(const Args& args, const CommandSpec& spec) : spec_(&spec) {
  const auto is_value = [&](const std::string& k) {
    const OptionSpec* o = spec.option(k);
    return o && o->value;
  };
  const auto is_flag = [&](const std::string& k) {
    const OptionSpec* o = spec.option(k);
    return o && !o->value;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-o" && is_value("output")) {  // the one short option: -o FILE
      if (i + 1 >= args.size()) throw UsageError{"option -o needs a value"};
      values_.emplace_back("output", args[++i]);
      continue;
    }
    if (a.size() < 2 || a.compare(0, 2, "--") != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string key = a.substr(2), val;
    const std::size_t eq = key.find('=');
    bool inline_value = false;
    if (eq != std::string::npos) {
      val = key.substr(eq + 1);
      key = key.substr(0, eq);
      inline_value = true;
    }
    if (is_flag(key)) {
      if (inline_value) throw UsageError{"option --" + key + " takes no value"};
      flags_.push_back(key);
    } else if (is_value(key)) {
      if (!inline_value) {
        if (i + 1 >= args.size()) throw UsageError{"option --" + key + " needs a value"};
        val = args[++i];
      }
      values_.emplace_back(key, val);
    } else {
      throw UsageError{"unknown option --" + key};
    }
  }
}

void Options::check_declared(const std::string& key, bool flag) const {
  const OptionSpec* o = spec_->option(key);
  if (!o || (o->value == nullptr) != flag)
    throw std::logic_error("vsdm " + std::string(spec_->name) + ": option --" + key + " is not declared as a " +
                           (flag ? "flag" : "value option") + " in cli/command_specs.cpp");
}

bool Options::flag(const std::string& key) const {
  check_declared(key, true);
  return std::find(flags_.begin(), flags_.end(), key) != flags_.end();
}

std::vector<std::string> Options::values(const std::string& key) const {
  check_declared(key, false);
  std::vector<std::string> out;
  for (const auto& kv : values_)
    if (kv.first == key) out.push_back(kv.second);
  return out;
}

std::optional<std::string> Options::value(const std::string& key) const {
  check_declared(key, false);
  std::optional<std::string> out;
  for (const auto& kv : values_)
    if (kv.first == key) out = kv.second;
  return out;
}

std::int64_t Options::int_value(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                std::int64_t hi) const {
  const auto v = value(key);
  if (!v) return fallback;
  std::int64_t x = 0;
  const auto r = std::from_chars(v->data(), v->data() + v->size(), x);
  if (r.ec != std::errc() || r.ptr != v->data() + v->size() || x < lo || x > hi)
    throw UsageError{"--" + key + " expects an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], found '" + *v + "'"};
  return x;
}

double Options::double_value(const std::string& key, double fallback, double lo, double hi) const {
  const auto v = value(key);
  if (!v) return fallback;
  const auto x = parse_double(*v);
  if (!x || !std::isfinite(*x) || *x < lo || *x > hi)
    throw UsageError{"--" + key + " expects a number in [" + format_double(lo) + ", " + format_double(hi) +
                     "], found '" + *v + "'"};
  return *x;
}

std::vector<std::string> mesh_files(const std::string& path) {
  try {
    if (format_from_path(path) != MeshFormat::TetGen) return {path};
    std::string node, ele;
    tetgen_pair_paths(path, node, ele);
    return {node, ele};
  } catch (const ParseError& e) {
    throw UsageError{e.what()};
  }
}

std::vector<std::int32_t> parse_label_list(const std::string& option, const std::string& text) {
  std::vector<std::int32_t> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string tok = text.substr(start, comma - start);
    std::int32_t x = 0;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), x);
    if (tok.empty() || r.ec != std::errc() || r.ptr != tok.data() + tok.size())
      throw UsageError{"--" + option + " expects labels like 12 or 4,43, found '" + text + "'"};
    out.push_back(x);
    start = comma + 1;
  }
  return out;
}

}  // namespace vsdm::cli
