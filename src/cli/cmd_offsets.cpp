// mvfit offsets learn: shift vectors from a fit output folder and ground truth
// (docs/offsets.md).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "commands.hpp"
#include "util.hpp"

namespace fs = std::filesystem;

namespace mvcli {
namespace {

using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct TruthFree { void operator()(mvfit_truth* p) const { mvfit_truth_free(p); } };
struct MapFree { void operator()(mvfit_joint_map* p) const { mvfit_joint_map_free(p); } };
struct OffFree { void operator()(mvfit_offsets* p) const { mvfit_offsets_free(p); } };

// One fitted frame of a `mvfit fit` output folder.
struct FitFrame {
  long number = 0;
  std::vector<double> pose, points;  // 3J; (J + K) x 3, NaN where null (J: the model's joints)
};

struct FitDir {
  std::string layout, model;
  std::vector<FitFrame> frames;
};

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) die(kInput, path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return json::parse(ss.str());
  } catch (const json::exception& e) {
    die(kInput, path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
}

void numbers(const json& a, size_t n, std::vector<double>& out, const std::string& where) {
  if (!a.is_array() || a.size() != n) die(kInput, where + ": expected " + std::to_string(n) + " values");
  for (const json& v : a) {
    if (v.is_null()) out.push_back(kNaN);
    else if (v.is_number()) out.push_back(v.get<double>());
    else die(kInput, where + ": a value is not a number");
  }
}

// J: the joints of model_name, the model the frames must have been fitted with.
FitDir read_fit_dir(const std::string& dir, size_t J, const std::string& model_name) {
  FitDir d;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) die(kInput, "--fit " + dir + ": no such folder");
  const std::string summary = dir + "/summary.json";
  if (!fs::exists(summary, ec)) die(kInput, "--fit " + dir + ": no summary.json (not an output folder of `mvfit fit`)");
  const json s = read_json(summary);
  if (!s.is_object() || s.value("command", "") != "fit")
    die(kInput, summary + ": not the summary of a `mvfit fit` run");
  d.model = s.value("model", "");
  d.layout = s.value("layout", "");
  if (!d.model.empty() && d.model != model_name)
    die(kUsage, "--fit " + dir + " was fitted with model '" + d.model + "', not '" + model_name +
                    "' (pass the same --model)");
  if (s.contains("offsets") && s["offsets"].is_string())
    die(kInput, "--fit " + dir + " was written with --offsets " + s["offsets"].get<std::string>() +
                    ": learn from a fit without offsets");
  std::vector<fs::path> files;
  if (fs::is_directory(dir + "/frames", ec))
    for (const auto& e : fs::directory_iterator(dir + "/frames", ec))
      if (e.path().extension() == ".json") files.push_back(e.path());
  if (files.empty()) die(kInput, "--fit " + dir + ": no frames/*.json");
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    const std::string where = p.string();
    const json f = read_json(where);
    if (!f.is_object() || f.value("format", "") != "mvfit-frame-1") die(kInput, where + ": not an mvfit-frame-1 file");
    if (!f.value("fitted", false)) continue;
    FitFrame fr;
    if (!f.contains("frame") || !f["frame"].is_number_integer()) die(kInput, where + ": no frame number");
    fr.number = f["frame"].get<long>();
    if (!f.contains("pose") || !f.contains("joints") || !f.contains("model_keypoints"))
      die(kInput, where + ": a fitted frame without pose, joints or model_keypoints");
    if (f["pose"].is_array() && f["pose"].size() != 3 * J)
      die(kInput, where + ": a pose of " + std::to_string(f["pose"].size()) + " values, the model '" + model_name +
                      "' has " + std::to_string(J) + " joints (" + std::to_string(3 * J) + " values)");
    numbers(f["pose"], 3 * J, fr.pose, where + " pose");
    for (const json* rows : {&f["joints"], &f["model_keypoints"]}) {
      if (!rows->is_array()) die(kInput, where + ": joints/model_keypoints are not lists");
      for (const json& r : *rows) numbers(r, 3, fr.points, where + " point");
    }
    if (f["joints"].size() != J)
      die(kInput, where + ": " + std::to_string(f["joints"].size()) + " joints, the model has " + std::to_string(J));
    for (double v : fr.pose)
      if (!std::isfinite(v)) die(kInput, where + ": pose has a null value");
    d.frames.push_back(std::move(fr));
  }
  if (d.frames.empty()) die(kNoData, "--fit " + dir + ": no fitted frame");
  return d;
}

std::unique_ptr<mvfit_joint_map, MapFree> load_map(const std::string& spec) {
  mvfit_joint_map* m = nullptr;
  std::error_code ec;
  if (fs::exists(spec, ec)) {
    check(mvfit_joint_map_load(&m, spec.c_str()), kInput, "--map " + spec);
  } else if (mvfit_joint_map_builtin(&m, spec.c_str()) != 0) {
    std::string names;
    for (size_t i = 0; mvfit_joint_map_builtin_name(i); ++i) names += std::string(i ? ", " : "") + mvfit_joint_map_builtin_name(i);
    die(kUsage, "--map " + spec + ": no such file and not a built-in map (" + names + ")");
  }
  return std::unique_ptr<mvfit_joint_map, MapFree>(m);
}

std::string choose_person(const mvfit_truth* t, const std::string& wanted, const std::string& path) {
  size_t n = 0;
  check(mvfit_truth_num_people(&n, t), kInternal, "truth");
  std::string ids;
  for (size_t i = 0; i < n; ++i) {
    const char* id = nullptr;
    check(mvfit_truth_person_id(&id, t, i), kInternal, "truth");
    if (!wanted.empty() && wanted == id) return wanted;
    ids += std::string(i ? ", " : "") + id;
  }
  if (!wanted.empty()) die(kInput, "--person " + wanted + ": " + path + " has no such person (" + ids + ")");
  if (n != 1) die(kUsage, "--truth " + path + " has " + std::to_string(n) + " people (" + ids + "): choose one with --person");
  return ids;
}

std::string mm3(const double* v) {
  char b[96];
  std::snprintf(b, sizeof b, "%+6.1f %+6.1f %+6.1f", 1000 * v[0], 1000 * v[1], 1000 * v[2]);
  return b;
}

}  // namespace

int run_offsets_learn(const OffsetsArgs& a) {
  std::error_code ec;
  if (fs::exists(a.out, ec) && !a.force) die(kOutput, "--out " + a.out + " exists (use --force to replace it)");
  ModelPtr model = load_model(a.model);
  const size_t nj = static_cast<size_t>(mvfit_model_num_joints(model.get()));
  const char* model_name = "";
  mvfit_model_name(model.get(), &model_name);
  const FitDir fit = read_fit_dir(a.fit, nj, model_name);
  LayoutPtr layout = load_layout(fit.layout);
  uint32_t K = 0;
  check(mvfit_layout_num_keypoints(&K, layout.get()), kInternal, "layout");

  mvfit_truth* tp = nullptr;
  check(mvfit_truth_load(&tp, a.truth.c_str(), nullptr), kInput, "--truth " + a.truth);
  std::unique_ptr<mvfit_truth, TruthFree> truth(tp);
  const std::string person = choose_person(tp, a.person, a.truth);
  auto map = load_map(a.map);
  size_t J = 0;
  check(mvfit_truth_num_joints(&J, tp), kInternal, "truth");
  std::vector<const char*> names(J);
  for (size_t j = 0; j < J; ++j) check(mvfit_truth_joint_name(&names[j], tp, j), kInternal, "truth");

  long lo, hi;
  parse_range(a.frames, lo, hi);
  std::vector<double> poses, points, gt;
  size_t used = 0;
  long first = -1, last = -1;
  for (const FitFrame& f : fit.frames) {
    if (f.number < lo || (hi >= 0 && f.number >= hi)) continue;
    if (f.points.size() != 3 * (nj + static_cast<size_t>(K)))
      die(kInput, "--fit " + a.fit + ": frame " + std::to_string(f.number) + " has " +
                      std::to_string(f.points.size() / 3 - nj) + " keypoints, layout " + fit.layout + " has " +
                      std::to_string(K));
    std::vector<double> t(3 * J);
    check(mvfit_truth_points(t.data(), J, nullptr, tp, f.number, person.c_str()), kInternal, "truth");
    if (std::none_of(t.begin(), t.end(), [](double x) { return std::isfinite(x); })) continue;  // not annotated
    poses.insert(poses.end(), f.pose.begin(), f.pose.end());
    points.insert(points.end(), f.points.begin(), f.points.end());
    gt.insert(gt.end(), t.begin(), t.end());
    ++used;
    if (first < 0) first = f.number;
    last = f.number;
  }
  if (used == 0)
    die(kNoData, "no fitted frame" + (a.frames.empty() ? std::string() : " in --frames " + a.frames) +
                     " has ground truth for person " + person + " in " + a.truth);
  const std::string note = "learned by `mvfit offsets learn` from " + a.fit + " (frames " + std::to_string(first) +
                           ".." + std::to_string(last) + ", " + std::to_string(used) + " with ground truth) against " +
                           a.truth + " person " + person + ", map " + a.map;
  mvfit_offset_samples s = MVFIT_OFFSET_SAMPLES_INIT;
  s.num_frames = used;
  s.num_points = nj + K;
  s.poses = poses.data();
  s.points = points.data();
  s.num_truth_joints = J;
  s.truth_joint_names = names.data();
  s.truth = gt.data();
  mvfit_offsets_learn_options lo_opts = MVFIT_OFFSETS_LEARN_OPTIONS_INIT;
  lo_opts.median = a.median ? 1 : 0;
  lo_opts.note = note.c_str();
  mvfit_offsets* op = nullptr;
  const int rc = mvfit_offsets_learn(&op, model.get(), layout.get(), map.get(), &s, &lo_opts);
  check(rc, rc == MVFIT_ENODATA ? kNoData : kInput, "learning offsets");
  std::unique_ptr<mvfit_offsets, OffFree> off(op);

  // Written beside --out and renamed, so a failed write leaves no half file.
  const std::string tmp = a.out + ".partial-" + std::to_string(::getpid());
  check(mvfit_offsets_save(op, tmp.c_str()), kOutput, "--out " + a.out);
  fs::rename(tmp, a.out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    die(kOutput, "--out " + a.out + ": cannot write");
  }
  size_t n = 0;
  check(mvfit_offsets_count(&n, op), kInternal, "offsets");
  std::printf("learned %zu offsets from %zu frames (%ld..%ld) of %s, person %s\n", n, used, first, last,
              a.truth.c_str(), person.c_str());
  std::printf("  %-22s %-15s %-22s %7s %s\n", "point", "frame joint", "offset x y z (mm)", "frames", "RMS before -> after (mm)");
  for (size_t i = 0; i < n; ++i) {
    mvfit_offset_info info;
    info.version = MVFIT_OFFSET_INFO_VERSION;
    check(mvfit_offsets_get(&info, op, i), kInternal, "offset");
    const char* fj = "";
    mvfit_model_joint_name(model.get(), info.frame_joint, &fj);
    std::printf("  %-22s %-15s %-22s %7zu %.1f -> %.1f\n", info.point, fj, mm3(info.offset).c_str(), info.samples,
                1000 * info.rms_before, 1000 * info.rms_after);
  }
  std::printf("offsets: %s\n", a.out.c_str());
  return kOk;
}

}  // namespace mvcli
