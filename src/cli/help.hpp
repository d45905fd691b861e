// Help and usage errors of the tool: a help layout that shows every option's
// value name and default, and the handling of what CLI11 does not forgive on
// its own (a bare `mvfit`, `mvfit help ...`, an unknown command or option:
// said so, with the closest name).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace mvcli {

// Options show as "--fps F    frame rate ... [default: 30]".
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* opt, bool positional) const override;
  std::string make_option_opts(const CLI::Option* opt) const override;
  std::string make_option_desc(const CLI::Option* opt) const override;
  std::string make_usage(const CLI::App* app, std::string name) const override;
};

// Handles the command line before CLI11 sees it: returns an exit code when
// the run is over (help printed, or an unknown command reported), nothing
// when CLI11 should parse it.
std::optional<int> preparse(CLI::App& app, const std::vector<std::string>& args);

// Prints a CLI11 parse error in the tool's style ("mvfit: error: ...", with a
// suggestion for an unknown option) and returns the exit code.
int report_parse_error(CLI::App& app, const CLI::ParseError& e, const std::vector<std::string>& args);

}  // namespace mvcli
