// mvfit calib convert IN OUT [--format F]
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "util.hpp"

namespace fs = std::filesystem;

namespace mvcli {

int run_calib_convert(const CalibArgs& args) {
  CalibArgs a = args;
  a.output = file_output(a.output, a.legacy_output, a.force, "calib convert");
  std::string fmt = a.format;
  if (fmt.empty()) {
    std::string e = fs::path(a.output).extension().string();
    if (e == ".toml") fmt = "toml";
    else if (e == ".yml" || e == ".yaml") fmt = "yaml";
    else if (e == ".json") fmt = "json";
    else die(kUsage, "--out " + a.output + ": cannot tell the format from the extension "
                     "(use .toml, .yml/.yaml, .json or --format)");
  }
  int format = fmt == "toml" ? MVFIT_CALIB_TOML : fmt == "yaml" ? MVFIT_CALIB_YAML
             : fmt == "json" ? MVFIT_CALIB_JSON : -1;
  if (format < 0) die(kUsage, "--format " + fmt + ": unknown (toml, yaml, json)");
  RigPtr rig = load_rig(a.input, "calib convert");
  size_t n = 0;
  check(mvfit_rig_camera_count(&n, rig.get()), kInternal, "rig");

  // Written beside OUT under a hidden name and renamed, so OUT is whole or absent.
  fs::path out = fs::absolute(a.output);
  std::error_code ec;
  fs::path tmp = out.parent_path() / ("." + out.filename().string() + ".partial" +
                                      std::to_string(::getpid()) + out.extension().string());
  int rc = mvfit_rig_save(rig.get(), tmp.c_str(), format);
  if (rc != 0) {
    fs::remove(tmp, ec);
    check(rc, kOutput, "--out " + a.output);
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    die(kOutput, "--out " + a.output + ": cannot write: " + ec.message());
  }
  std::printf("wrote %s (%zu cameras, %s)\n", a.output.c_str(), n, fmt.c_str());
  return kOk;
}

}  // namespace mvcli
