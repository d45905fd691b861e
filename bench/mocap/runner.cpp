#include <cmath>
#include <ctime>
#include <cstdio>
#include <exception>
#include <optional>

#include "core/fit/fit_2d.hpp"
#include "core/layout/layout.hpp"
#include "core/model/kinematics.hpp"
#include "io/npz/default_model.hpp"
#include "io/npz/npz.hpp"
#include "core/take/take.hpp"
#include "detector_points.hpp"
#include "metrics.hpp"
#include "mocap_bench.hpp"

namespace bench {
namespace {

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

}  // namespace

namespace {
std::optional<mvfit::Model> g_body;  // set once by main before any capture
}  // namespace

const mvfit::Model& body_model() { return g_body ? *g_body : mvfit::io::default_model(); }

void set_body_model(const std::string& path) { g_body = mvfit::io::load_model_npz(path); }

mvfit::fit::FitOptions cli_options(bool robust) {
  mvfit::fit::FitOptions o;  // src/cli/fit_frame.cpp: defaults, shape held after 10 frames
  o.robust_triangulation = robust;
  o.shape_frames = 10;
  return o;
}

std::vector<std::vector<FrameScore>> run_fit(const std::vector<Capture>& captures, const RigSpec& rig,
                                             const FitVariant& variant) {
  using namespace mvfit::fit;
  const mvfit::Model& model = body_model();
  const mvfit::Layout layout = variant.layout ? *variant.layout : mvfit::builtin_layout("BODY_25");
  FitLayout fl = from_layout(layout, model);
  if (variant.detector_layout) DetectorPoints(model, layout).attach(fl);
  Fitter fitter(model, variant.options);
  fitter.set_layout(fl);
  if (variant.prior) fitter.set_pose_prior(variant.prior);
  fitter.set_joint_limits(variant.limits);
  mvfit::Triangulator tri(rig.rig);
  const int K = fl.size();
  mvfit::MatX3 verts(model.num_vertices(), 3), joints(24, 3);
  std::vector<std::vector<FrameScore>> out;
  auto model_ptr = std::shared_ptr<const mvfit::Model>(&model, [](const mvfit::Model*) {});
  auto score_joints = [&](const FitResult& r, const CaptureFrame& fr, FrameScore& s) {
    mvfit::forward(model, r.betas.data(), static_cast<int>(r.betas.size()), r.pose.data(), r.trans, nullptr,
                   joints.data());
    s.joints_mm = mean_error_mm(joints, fr.joints);
    for (int j = 0; j < 24; ++j) s.per_joint_mm[j] = 1e3 * (joints.row(j) - fr.joints.row(j)).norm();
    s.pa_mm = pa_error_mm(joints, fr.joints);
    s.fit_joints = joints;
    s.fit_kp_mm.assign(static_cast<size_t>(K), std::nan(""));
    for (int k = 0; k < K && k < r.keypoints.rows(); ++k)
      s.fit_kp_mm[static_cast<size_t>(k)] = 1e3 * (r.keypoints.row(k) - fr.keypoints.row(k)).norm();
  };
  for (const Capture& c : captures) {
    fitter.reset();  // one take, one person: a sequence
    std::unique_ptr<mvfit::take::Take> take;
    if (variant.refine)
      take = std::make_unique<mvfit::take::Take>(model_ptr, fl, fitter.shared_pose_prior(), rig.rig.cameras(),
                                                 variant.take, fitter.num_betas());
    std::vector<FrameScore> scores;
    for (size_t f = 0; f < c.frames.size(); ++f) {
      const CaptureFrame& fr = c.frames[f];
      FrameScore s;
      const double c0 = cpu_now();
      try {
        const FitResult r = fit_2d(fitter, tri, fr.obs.data(), K);
        s.cpu_s = cpu_now() - c0;
        s.ok = r.ok();
        std::vector<bool> present(static_cast<size_t>(K));
        for (int k = 0; k < K; ++k) present[static_cast<size_t>(k)] = r.target_conf[static_cast<size_t>(k)] > 0;
        s.tri_mm = mean_error_mm(r.target, fr.keypoints, present);
        s.tri_kp_mm.assign(static_cast<size_t>(K), std::nan(""));
        for (int k = 0; k < K; ++k)
          if (present[static_cast<size_t>(k)])
            s.tri_kp_mm[static_cast<size_t>(k)] = 1e3 * (r.target.row(k) - fr.keypoints.row(k)).norm();
        s.view_mask = r.view_mask;
        if (s.ok) score_joints(r, fr, s);
        if (take) take->add_frame(&r, fr.obs.data(), variant.options.use_confidence);
      } catch (const std::exception& e) {
        s.cpu_s = cpu_now() - c0;
        std::fprintf(stderr, "  %s / %s frame %zu: %s\n", variant.name.c_str(), c.take.c_str(), f, e.what());
        if (take) take->add_frame(nullptr, nullptr, true);
      }
      scores.push_back(s);
    }
    if (take && !scores.empty()) {  // the whole capture at once, as `mvfit fit` for takes up to its window
      const mvfit::MatX3 layout_offsets = take->keypoint_offsets();
      const double c0 = cpu_now();
      take->refine(0, c.frames.size());
      const double per_frame = (cpu_now() - c0) / static_cast<double>(c.frames.size());
      if (variant.take.learn_offsets) {  // what was learned, for docs/fitting.md
        const mvfit::MatX3 learned = take->keypoint_offsets();
        for (int k = 0; k < learned.rows(); ++k)
          if (std::isfinite(learned(k, 0)))
            std::fprintf(stderr, "  %s %s: %s (%+.1f %+.1f %+.1f) cm from (%+.1f %+.1f %+.1f)\n",
                         variant.name.substr(0, 2).c_str(), c.take.c_str(), fl.keypoints[static_cast<size_t>(k)].name.c_str(),
                         100 * learned(k, 0), 100 * learned(k, 1), 100 * learned(k, 2), 100 * layout_offsets(k, 0),
                         100 * layout_offsets(k, 1), 100 * layout_offsets(k, 2));
      }
      for (size_t f = 0; f < c.frames.size(); ++f) {
        FrameScore& s = scores[f];
        s.cpu_s += per_frame;
        if (s.ok) score_joints(take->result(f), c.frames[f], s);
      }
    }
    out.push_back(std::move(scores));
  }
  return out;
}

}  // namespace bench
