// The tool's command line: every subcommand, its options, their value names
// and defaults (CLI11), filled into the argument structs of commands.hpp.
#pragma once

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace mvcli {

struct AllArgs {
  FitArgs fit, tri;
  DemoArgs demo;
  ModelArgs minfo, mexp, mconv;
  CalibArgs cconv;
  OffsetsArgs olearn;
};

struct Commands {
  CLI::App *fit, *tri, *demo, *model_info, *model_export, *model_convert, *calib_convert, *offsets_learn;
};

Commands build_app(CLI::App& app, AllArgs& a);

}  // namespace mvcli
