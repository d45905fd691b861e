#include "util.hpp"

#include <unistd.h>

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

ModelPtr load_model(const std::string& path) {
  mvfit_model* m = nullptr;
  if (path.empty())
    check(mvfit_model_new_default(&m), kInternal, "default model");
  else
    check(mvfit_model_load(&m, path.c_str()), kInput, "model " + path);
  return ModelPtr(m);
}

LayoutPtr load_layout(const std::string& name) {
  mvfit_layout* l = nullptr;
  int rc = mvfit_layout_builtin(&l, name.c_str());
  if (rc != 0) {
    std::string names;
    for (uint32_t i = 0; mvfit_layout_builtin_name(i); ++i)
      names += std::string(i ? ", " : "") + mvfit_layout_builtin_name(i);
    die(kUsage, "--layout " + name + ": unknown layout (known: " + names + ")");
  }
  return LayoutPtr(l);
}

RigPtr load_rig(const std::string& path) {
  mvfit_rig* r = nullptr;
  check(mvfit_rig_load(&r, path.c_str()), kInput, "calibration " + path);
  return RigPtr(r);
}

}  // namespace mvcli
