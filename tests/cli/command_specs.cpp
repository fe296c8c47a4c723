// Tests for cli/command_specs.h, through the vsdm executable: every command's
// --help (and -h, and `vsdm help COMMAND`) exits 0 and names every option of
// the command's spec, and the parser accepts exactly those options. The
// option lists come from the same table the parser uses (this file compiles
// cli/command_specs.cpp), so a help text and a parser that drift apart fail
// here.

#include <catch2/catch.hpp>

#include <string>

#include "cli/command_specs.h"
#include "tests/support/run_vsdm.h"

using vsdm::test::Run;
using vsdm::test::run;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("vsdm --help lists every command", "[cli][help]") {
  const Run r = run("--help");
  CHECK(r.status == 0);
  CHECK(run("help").output == r.output);
  CHECK(run("-h").output == r.output);
  REQUIRE(vsdm::cli::command_specs().size() >= 10);
  for (const vsdm::cli::CommandSpec& s : vsdm::cli::command_specs()) {
    INFO(s.name);
    CHECK(contains(r.output, "\n  " + std::string(s.name) + " " + s.synopsis + "\n      " + s.summary + "\n"));
  }
  // Without a command: the same list, on stderr, exit 2.
  const Run none = run("");
  CHECK(none.status == 2);
  CHECK(none.output == r.output);
}

TEST_CASE("vsdm COMMAND --help prints the command's usage and every option it accepts", "[cli][help]") {
  for (const vsdm::cli::CommandSpec& s : vsdm::cli::command_specs()) {
    const std::string name = s.name;
    INFO(name);
    const Run r = run(name + " --help");
    CHECK(r.status == 0);
    CHECK(r.output.rfind("usage: vsdm " + name + " " + s.synopsis + "\n", 0) == 0);
    CHECK(contains(r.output, "  -h, --help "));
    for (const vsdm::cli::OptionSpec& o : s.options) {
      INFO(o.name);
      const std::string shown = std::string(std::string(o.name) == "output" ? "-o, " : "") + "--" + o.name +
                                (o.value ? std::string(" ") + o.value : std::string());
      CHECK(contains(r.output, "\n  " + shown + " "));
    }
    // The other spellings, and help wins over anything else on the line.
    CHECK(run(name + " -h").output == r.output);
    CHECK(run("help " + name).output == r.output);
    const Run late = run(name + " some/input.mesh --bogus-option --help");
    CHECK(late.status == 0);
    CHECK(late.output == r.output);
  }
}

TEST_CASE("the parser accepts exactly the options each spec declares", "[cli][help]") {
  for (const vsdm::cli::CommandSpec& s : vsdm::cli::command_specs()) {
    const std::string name = s.name;
    INFO(name);
    const Run unknown = run(name + " --vsdm-no-such-option");
    CHECK(unknown.status == 2);
    CHECK(contains(unknown.output, "vsdm " + name + ": unknown option --vsdm-no-such-option\nusage: vsdm " + name + " " +
                                       s.synopsis + "\n(vsdm " + name + " --help lists the options)"));
    for (const vsdm::cli::OptionSpec& o : s.options) {
      INFO(o.name);
      if (o.value) {
        // Known, and known to take a value.
        const Run r = run(name + " --" + o.name);
        CHECK(r.status == 2);
        CHECK(contains(r.output, "option --" + std::string(o.name) + " needs a value"));
        const Run eq = run(name + " --" + o.name + "=x --vsdm-no-such-option");
        CHECK(eq.status == 2);
        CHECK(contains(eq.output, "unknown option --vsdm-no-such-option"));
      } else {
        // Known, and known to be a flag.
        const Run r = run(name + " --" + o.name + " --vsdm-no-such-option");
        CHECK(r.status == 2);
        CHECK(contains(r.output, "unknown option --vsdm-no-such-option"));
        const Run v = run(name + " --" + o.name + "=1");
        CHECK(v.status == 2);
        CHECK(contains(v.output, "option --" + std::string(o.name) + " takes no value"));
      }
    }
  }
  // -o is --output, for the commands that have it.
  const Run o = run("map -o");
  CHECK(o.status == 2);
  CHECK(contains(o.output, "option -o needs a value"));
}
