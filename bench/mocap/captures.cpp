#include "detector_points.hpp"
#include "mocap_bench.hpp"

#include "core/fit/fit_layout.hpp"
#include "core/fit/model_keypoints.hpp"
#include "core/layout/layout.hpp"
#include "core/model/kinematics.hpp"

namespace bench {
namespace {

std::vector<double> project_exact(const mvfit::Rig& rig, const mvfit::MatX3& kp) {
  const int K = static_cast<int>(kp.rows());
  std::vector<double> obs(static_cast<size_t>(rig.size()) * K * 3, 0.0);
  for (int v = 0; v < rig.size(); ++v)
    for (int k = 0; k < K; ++k) {
      Eigen::Vector2d p;
      if (!rig[v].project(kp.row(k).transpose(), &p)) continue;
      if (p.x() < 0 || p.y() < 0 || p.x() >= rig[v].width || p.y() >= rig[v].height) continue;
      double* o = &obs[(static_cast<size_t>(v) * K + k) * 3];
      o[0] = p.x();
      o[1] = p.y();
      o[2] = 0.9;
    }
  return obs;
}

}  // namespace

std::vector<Capture> make_captures(const std::vector<Take>& takes, const std::vector<std::vector<double>>& shapes,
                                   const RigSpec& rig, const CaptureSpec& spec, uint64_t seed,
                                   CaptureTotals* totals, std::string* notes) {
  const mvfit::Model& model = body_model();
  const mvfit::Layout layout = mvfit::builtin_layout("BODY_25");
  const mvfit::fit::FitLayout fl = mvfit::fit::from_layout(layout, model);
  mvfit::fit::ModelKeypoints mk(model, fl, 10);
  mvfit::fit::KeypointEval kev = mk.make_eval();
  const DetectorPoints dp(model, layout);
  if (notes) *notes = dp.describe();
  Detector det(rig.rig, model, lr_pairs(layout));
  Rng rng(seed);
  std::vector<Capture> out;
  const int N = model.num_vertices();
  mvfit::MatX3 verts(N, 3);
  for (size_t t = 0; t < takes.size(); ++t) {
    Capture c;
    c.take = takes[t].name;
    c.betas = shapes[t % shapes.size()];
    c.betas.resize(10, 0.0);
    for (size_t f = 0; f < takes[t].pose.size(); ++f) {
      CaptureFrame fr;
      fr.joints.resize(24, 3);
      const double* pose = takes[t].pose[f].data();
      const double* trans = takes[t].trans[f].data();
      mvfit::forward(model, c.betas.data(), 10, pose, trans, verts.data(), fr.joints.data());
      mk.evaluate(c.betas.data(), pose, trans, false, kev);
      fr.keypoints = kev.points;
      dp.apply(verts, fr.keypoints);
      fr.obs = spec.exact ? project_exact(rig.rig, fr.keypoints)
                          : det.detect(verts, fr.keypoints, spec.detector, rng, totals ? &totals->det : nullptr);
      if (totals) ++totals->frames;
      c.frames.push_back(std::move(fr));
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace bench
