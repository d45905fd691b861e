// mvfit: multi-view body fitting from the command line (docs/cli.md).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <mutex>
#include <set>
#include <string>

#include "args.hpp"
#include "help.hpp"
#include "util.hpp"

namespace {

// The first signal asks the run to stop cleanly (removing its partial output);
// a second one kills as usual.
void on_signal(int sig) {
  mvcli::g_interrupted = 1;
  std::signal(sig, SIG_DFL);
}

// The library's warnings, each distinct one once: a model that cannot attach
// a layout's face says so once, not once per frame the demo evaluates.
void log_once(int level, const char* message, void*) {
  static std::mutex m;
  static std::set<std::string> seen;
  std::lock_guard<std::mutex> lock(m);
  if (!seen.insert(message ? message : "").second) return;
  static const char* names[] = {"debug", "info", "warning", "error"};
  std::fprintf(stderr, "mvfit %s: %s\n", names[level & 3], message ? message : "");
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  mvfit_log_set_callback(log_once, nullptr, MVFIT_LOG_WARNING);

  CLI::App app{"mvfit " MVFIT_VERSION_STRING
               ": fit an SMPL-family body to calibrated multi-view 2D keypoints.\n"
               "Exit codes: 0 ok, 1 internal error, 2 usage, 3 bad input, 4 cannot write output,\n"
               "5 nothing could be fitted, 130 interrupted (docs/cli.md).",
               "mvfit"};
  mvcli::AllArgs a;
  const mvcli::Commands c = mvcli::build_app(app, a);
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (auto rc = mvcli::preparse(app, args)) return *rc;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return mvcli::report_parse_error(app, e, args);
  }

  try {
    if (*c.fit) return mvcli::run_fit(a.fit);
    if (*c.tri) return mvcli::run_triangulate(a.tri);
    if (*c.demo) return mvcli::run_demo(a.demo);
    if (*c.model_info) return mvcli::run_model_info(a.minfo);
    if (*c.model_export) return mvcli::run_model_export(a.mexp);
    if (*c.model_convert) return mvcli::run_model_convert(a.mconv);
    if (*c.calib_convert) return mvcli::run_calib_convert(a.cconv);
    if (*c.offsets_learn) return mvcli::run_offsets_learn(a.olearn);
  } catch (const mvcli::CliError& e) {
    std::fprintf(stderr, "mvfit: error: %s\n", e.what());
    return e.exit_code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mvfit: internal error: %s\n", e.what());
    return mvcli::kInternal;
  }
  std::printf("%s", app.help().c_str());
  return mvcli::kUsage;
}
