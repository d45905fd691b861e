// Shared bits of the mvfit tool: exit codes, errors, RAII for C handles.
#pragma once

#include <mvfit/mvfit.h>

#include <csignal>
#include <memory>
#include <stdexcept>
#include <string>

namespace mvcli {

// Exit codes (docs/cli.md).
enum Exit : int {
  kOk = 0,
  kInternal = 1,     // unexpected failure (a bug)
  kUsage = 2,        // bad command line: unknown option, bad value, unknown layout
  kInput = 3,        // an input file or folder is missing, unreadable or malformed
  kOutput = 4,       // the output folder cannot be created or written
  kNoData = 5,       // nothing could be fitted/triangulated (every frame skipped)
  kInterrupted = 130 // SIGINT / SIGTERM; partial outputs were removed
};

struct CliError : std::runtime_error {
  CliError(int code, const std::string& msg) : std::runtime_error(msg), exit_code(code) {}
  int exit_code;
};

[[noreturn]] inline void die(int code, const std::string& msg) { throw CliError(code, msg); }

// The library's message in the user's words: without the C function that
// failed ("mvfit_rig_load_opts: ") or the error code's symbol.
std::string user_message(const mvfit_error* e);

// Throws CliError(exit_code, context + ": " + the library's message) when rc !=
// 0. A context ending in the file the message starts with says it once
// ("--calib a.toml: a.toml: not a ..." -> "--calib a.toml: not a ...").
void check(int rc, int exit_code, const std::string& context);

// Set by the SIGINT/SIGTERM handler; long loops call check_interrupted().
extern volatile std::sig_atomic_t g_interrupted;
inline void check_interrupted() {
  if (g_interrupted) die(kInterrupted, "interrupted");
}

struct ModelFree { void operator()(mvfit_model* p) const { mvfit_model_free(p); } };
struct RigFree { void operator()(mvfit_rig* p) const { mvfit_rig_free(p); } };
struct LayoutFree { void operator()(mvfit_layout* p) const { mvfit_layout_free(p); } };
using ModelPtr = std::unique_ptr<mvfit_model, ModelFree>;
using RigPtr = std::unique_ptr<mvfit_rig, RigFree>;
using LayoutPtr = std::unique_ptr<mvfit_layout, LayoutFree>;

// The default model, or the model file (.npz or .pkl, any skeleton) at path. what: how the user named it
// ("--model"). Exit kInput naming the option and the file.
ModelPtr load_model(const std::string& path, const std::string& what = "--model");
// A built-in layout by any spelling users type (names.hpp); exit kUsage
// suggesting the closest name.
LayoutPtr load_layout(const std::string& name, const std::string& what = "--layout");
// A calibration file (exit kInput naming the option and the file).
RigPtr load_rig(const std::string& path, const std::string& what = "--calib");
// Exit kInput "WHAT PATH: no such file" (or "is a folder") unless path is a
// readable regular file.
void require_file(const std::string& path, const std::string& what);

// The single output file of `model export` / `calib convert`: --out, or the
// old positional form (a deprecation note on stderr). Exit kUsage when neither
// or both are given, kOutput when it exists without --force or its folder is
// missing.
std::string file_output(const std::string& out, const std::string& legacy, bool force, const std::string& command);

bool stderr_is_tty();

// --frames A:B (file frame numbers, B exclusive; A: or :B): lo = A (0 if
// absent), hi = B (-1 if absent). Exit kUsage on a malformed range.
void parse_range(const std::string& frames, long& lo, long& hi);

}  // namespace mvcli
