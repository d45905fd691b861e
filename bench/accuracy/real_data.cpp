#include "real_data.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include "core/fit/fit_2d.hpp"
#include "core/layout/layout.hpp"
#include "io/npz/default_model.hpp"
#include "core/triangulate/select_person.hpp"
#include "io/calib/calib.hpp"
#include "io/keypoints/keypoint_folders.hpp"
#include "metrics.hpp"
#include "runner.hpp"

namespace bench {
namespace {

using namespace mvfit::fit;

constexpr double kMinConf = 0.3;  // detections scored: those a user would trust

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace

std::string real_data_report(const std::string& demo, int max_frames) {
  const std::string calib_path = demo + "/calibration/Calib_qualisys.toml";
  const std::string pose_dir = demo + "/S00_P00_T01_BalancingTrial/pose";
  if (!std::filesystem::exists(calib_path) || !std::filesystem::is_directory(pose_dir))
    return "_Skipped: " + demo + " is absent (the Pose2Sim demo data is not shipped with mvfit)._\n";

  const mvfit::Rig rig = mvfit::calib::load(calib_path);
  const std::vector<std::string> dirs = mvfit::io::discover_camera_dirs(pose_dir);
  const mvfit::KeypointSequence seq =
      mvfit::io::read_keypoint_folders(dirs, 25, mvfit::io::KeypointFormat::openpose);
  const std::vector<mvfit::Selection> sel = mvfit::select_sequence(seq, rig);
  const mvfit::Model& model = mvfit::io::default_model();
  const FitLayout fl = from_layout(mvfit::builtin_layout("BODY_25B"), model);
  const int K = fl.size(), V = rig.size();
  const int F = std::min(seq.num_frames(), max_frames);

  // Rows: the cold per-frame fit (variant 4 of table 1) and the sequence mode.
  const std::vector<Variant> all = table1_variants(10);
  std::ostringstream md;
  md << "Pose2Sim demo `S00_P00_T01_BalancingTrial`: " << V << " cameras, " << F
     << " frames, OpenPose BODY_25B detections, person chosen per frame by `select_sequence`; "
        "the fitted model keypoints are projected into each camera and compared with the detections "
        "of confidence >= " << kMinConf << ". Pixel errors: median / 90th percentile.\n\n";
  md << "| variant | frames fitted |";
  for (int v = 0; v < V; ++v) md << " " << rig[v].name << " |";
  md << " all cameras | triangulation only (all cameras) |\n|---|---|";
  for (int v = 0; v <= V + 1; ++v) md << "---|";
  md << "\n";
  mvfit::Triangulator tri(rig);
  for (int vi : {3, 4}) {
    Fitter fitter(model, all[static_cast<size_t>(vi)].options);
    fitter.set_layout(fl);
    std::vector<std::vector<double>> err(static_cast<size_t>(V));
    std::vector<double> all_err, tri_err;
    int fitted = 0;
    std::vector<double> frame(static_cast<size_t>(V) * K * 3);
    for (int f = 0; f < F; ++f) {
      if (!all[static_cast<size_t>(vi)].sequence) fitter.reset();
      if (!sel[static_cast<size_t>(f)].found()) continue;
      mvfit::fill_frame(seq.people[static_cast<size_t>(f)], sel[static_cast<size_t>(f)].person, K, frame.data());
      FitResult r;
      try {
        r = fit_2d(fitter, tri, frame.data(), K);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "  real data frame %d: %s\n", f, e.what());
        continue;
      }
      if (!r.ok()) continue;
      ++fitted;
      for (int v = 0; v < V; ++v)
        for (int k = 0; k < K; ++k) {
          const double* o = &frame[(static_cast<size_t>(v) * K + k) * 3];
          if (o[2] < kMinConf || !fl.keypoints[k].attached()) continue;
          Eigen::Vector2d px;
          if (rig[v].project(r.keypoints.row(k).transpose(), &px)) {
            const double e = std::hypot(px.x() - o[0], px.y() - o[1]);
            err[static_cast<size_t>(v)].push_back(e);
            all_err.push_back(e);
          }
          if (r.target_conf[static_cast<size_t>(k)] > 0 && rig[v].project(r.target.row(k).transpose(), &px))
            tri_err.push_back(std::hypot(px.x() - o[0], px.y() - o[1]));
        }
    }
    md << "| " << all[static_cast<size_t>(vi)].name.substr(vi == 3 ? 2 : 0)
       << (vi == 3 ? " (weighted + BOC, cold)" : " (warm, shape held)") << " | " << fitted << " / " << F
       << " (" << fmt("%.0f", 100.0 * fitted / std::max(1, F)) << " %) |";
    for (int v = 0; v < V; ++v)
      md << " " << fmt("%.1f", median(err[static_cast<size_t>(v)])) << " / "
         << fmt("%.1f", percentile(err[static_cast<size_t>(v)], 0.9)) << " |";
    md << " " << fmt("%.1f", median(all_err)) << " / " << fmt("%.1f", percentile(all_err, 0.9)) << " | "
       << fmt("%.1f", median(tri_err)) << " / " << fmt("%.1f", percentile(tri_err, 0.9)) << " |\n";
  }
  int found = 0;
  for (int f = 0; f < F; ++f) found += sel[static_cast<size_t>(f)].found();
  md << "\nPerson found in " << found << " of " << F << " frames. The last column projects the "
        "triangulated keypoints instead of the fitted model: the floor set by detections and calibration.\n";
  return md.str();
}

}  // namespace bench
