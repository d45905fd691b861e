#include "util.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "names.hpp"

namespace mvcli {

volatile std::sig_atomic_t g_interrupted = 0;

bool stderr_is_tty() { return ::isatty(2) == 1; }

void parse_range(const std::string& frames, long& lo, long& hi) {
  lo = 0;
  hi = -1;
  if (frames.empty()) return;
  size_t colon = frames.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    if (colon > 0) lo = std::stol(frames.substr(0, colon));
    if (colon + 1 < frames.size()) hi = std::stol(frames.substr(colon + 1));
  } catch (const std::exception&) {
    die(kUsage, "--frames " + frames + ": expected A:B (e.g. 0:100, 10:, :50)");
  }
}

std::string user_message(const mvfit_error* e) {
  std::string m = e && e->message ? e->message : "unknown error";
  // The C shim prefixes the function's name: "mvfit_rig_load_opts: ...".
  if (m.rfind("mvfit_", 0) == 0) {
    const size_t colon = m.find(": ");
    if (colon != std::string::npos && m.find_first_of(" '\"/", 0) > colon) m.erase(0, colon + 2);
  }
  return m;
}

void check(int rc, int exit_code, const std::string& context) {
  if (rc == 0) return;
  std::string m = user_message(mvfit_error_last());
  const size_t sp = context.rfind(' ');
  if (sp != std::string::npos) {
    const std::string file = context.substr(sp + 1);
    for (const std::string& p : {file + ": ", "'" + file + "': "})
      if (m.rfind(p, 0) == 0) m.erase(0, p.size());
  }
  die(exit_code, context + ": " + m);
}

std::string file_output(const std::string& out, const std::string& legacy, bool force, const std::string& command) {
  namespace fs = std::filesystem;
  if (!out.empty() && !legacy.empty() && out != legacy)
    die(kUsage, command + ": give the output once, as --out FILE (not also as " + legacy + ")");
  if (out.empty() && legacy.empty()) die(kUsage, command + ": --out FILE is required");
  const std::string path = out.empty() ? legacy : out;
  if (out.empty())
    std::fprintf(stderr, "mvfit: note: mvfit %s: the output as a positional argument is deprecated: write --out %s\n",
                 command.c_str(), path.c_str());
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (fs::is_directory(abs, ec)) die(kOutput, "--out " + path + ": is a folder");
  if (!fs::is_directory(abs.parent_path(), ec))
    die(kOutput, "--out " + path + ": folder " + abs.parent_path().string() + " does not exist");
  if (fs::exists(abs, ec) && !force) die(kOutput, "--out " + path + ": exists (use --force to replace it)");
  return path;
}

void require_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) die(kUsage, what + ": empty path");
  if (!fs::exists(path, ec)) die(kInput, what + " " + path + ": no such file");
  if (fs::is_directory(path, ec)) die(kInput, what + " " + path + ": is a folder, not a file");
  if (::access(path.c_str(), R_OK) != 0) die(kInput, what + " " + path + ": cannot be read (" + std::strerror(errno) + ")");
}

ModelPtr load_model(const std::string& path, const std::string& what) {
  mvfit_model* m = nullptr;
  if (path.empty()) {
    check(mvfit_model_new_default(&m), kInternal, "the default model");
  } else {
    require_file(path, what);
    check(mvfit_model_load(&m, path.c_str()), kInput, what + " " + path);
  }
  return ModelPtr(m);
}

LayoutPtr load_layout(const std::string& name, const std::string& what) {
  const std::string resolved = resolve_layout_name(name);
  mvfit_layout* l = nullptr;
  if (resolved.empty() || mvfit_layout_builtin(&l, resolved.c_str()) != 0) {
    const std::vector<std::string> names = builtin_layout_names();
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    die(kUsage, what + " " + name + ": unknown layout" + did_you_mean(name, names) + "; the layouts are " + known +
                    " (any case, with or without '_')");
  }
  return LayoutPtr(l);
}

RigPtr load_rig(const std::string& path, const std::string& what) {
  require_file(path, what);
  mvfit_rig* r = nullptr;
  check(mvfit_rig_load(&r, path.c_str()), kInput, what + " " + path);
  return RigPtr(r);
}

}  // namespace mvcli
