#include "runner.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <memory>

#include "core/fit/fit_2d.hpp"
#include "core/fit/model_keypoints.hpp"
#include "core/layout/layout.hpp"
#include "core/model/kinematics.hpp"
#include "io/npz/default_model.hpp"
#include "metrics.hpp"
#include "motions.hpp"

namespace bench {
namespace {

using mvfit::MatX3;
using namespace mvfit::fit;

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Truth {
  MatX3 joints, vertices, keypoints;
};

}  // namespace

std::vector<Variant> table1_variants(int shape_frames) {
  std::vector<Variant> v(5);
  v[0].name = "unweighted DLT + stage 2";
  v[0].options.use_confidence = false;
  v[0].options.use_boc = false;
  for (int i = 0; i < 3; ++i) v[i].options.robust_triangulation = false;  // the paper's rows
  v[1].name = "weighted DLT + stage 2";
  v[1].options.use_boc = false;
  v[2].name = "weighted DLT + BOC + stage 2";
  v[3].name = "+ robust triangulation";
  v[3].options.robust_triangulation = true;
  v[4].name = "+ sequence mode";
  v[4].options.robust_triangulation = true;
  v[4].options.shape_frames = shape_frames;
  v[4].sequence = true;
  return v;
}

Results run_condition(const RigSpec& rig, const Condition& cond, const std::vector<Variant>& variants,
                      int frames, uint64_t seed, CaptureStats* stats) {
  const mvfit::Model& model = mvfit::io::default_model();
  const mvfit::Layout layout = mvfit::builtin_layout("BODY_25");
  const FitLayout fl = from_layout(layout, model);
  ModelKeypoints mk(model, fl, 10);
  KeypointEval kev = mk.make_eval();
  Detector det(rig.rig, model, lr_pairs(layout));
  mvfit::Triangulator tri(rig.rig);
  std::vector<std::unique_ptr<Fitter>> fitters;
  for (const Variant& v : variants) {
    fitters.push_back(std::make_unique<Fitter>(model, v.options));
    fitters.back()->set_layout(fl);
  }
  const int K = fl.size(), N = model.num_vertices();
  const int M = static_cast<int>(motion_names().size());
  Results res(variants.size(), std::vector<std::vector<FrameOut>>(static_cast<size_t>(M)));
  Rng rng(seed);
  MatX3 fit_verts(N, 3), fit_joints(24, 3);
  for (int m = 0; m < M; ++m) {
    const Motion motion = make_motion(model, m, frames);
    std::vector<Truth> truth(static_cast<size_t>(frames));
    std::vector<std::vector<double>> obs(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) {
      const BodyParams& b = motion.frames[static_cast<size_t>(f)];
      Truth& t = truth[static_cast<size_t>(f)];
      t.vertices.resize(N, 3);
      t.joints.resize(24, 3);
      mvfit::forward(model, b.betas.data(), 10, b.pose, b.trans, t.vertices.data(), t.joints.data());
      mk.evaluate(b.betas.data(), b.pose, b.trans, false, kev);
      t.keypoints = kev.points;
      obs[static_cast<size_t>(f)] = det.detect(t.vertices, t.keypoints, cond.detector, rng, stats ? &stats->det : nullptr);
      if (stats) ++stats->frames;
    }
    for (size_t vi = 0; vi < variants.size(); ++vi) {
      Fitter& fitter = *fitters[vi];
      fitter.reset();
      for (int f = 0; f < frames; ++f) {
        if (!variants[vi].sequence) fitter.reset();  // every frame cold
        const Truth& t = truth[static_cast<size_t>(f)];
        FrameOut o;
        const double c0 = cpu_now();
        try {
          const FitResult r = fit_2d(fitter, tri, obs[static_cast<size_t>(f)].data(), K);
          o.cpu_s = cpu_now() - c0;
          o.ok = r.ok();
          o.tri_s = r.triangulation_seconds;
          o.s1_s = r.stage[0].seconds;
          o.s2_s = r.stage[1].seconds;
          o.it1 = r.stage[0].iterations;
          o.it2 = r.stage[1].iterations;
          o.ran1 = r.stage[0].ran;
          o.warm = r.warm;
          o.restarted = r.restarted;
          std::vector<bool> present(static_cast<size_t>(K));
          int np = 0;
          for (int k = 0; k < K; ++k) np += (present[static_cast<size_t>(k)] = r.target_conf[static_cast<size_t>(k)] > 0);
          o.tri_mm = mean_error_mm(r.target, t.keypoints, present);
          o.tri_share = double(np) / K;
          if (o.ok) {
            mvfit::forward(model, r.betas.data(), static_cast<int>(r.betas.size()), r.pose.data(), r.trans,
                           fit_verts.data(), fit_joints.data());
            o.joints_mm = mean_error_mm(fit_joints, t.joints);
            o.keypoints_mm = mean_error_mm(r.keypoints, t.keypoints);
            o.pa_mm = pa_error_mm(fit_joints, t.joints);
            o.vertex_mm = mean_error_mm(fit_verts, t.vertices);
          }
        } catch (const std::exception& e) {  // e.g. too few keypoints triangulated
          o.cpu_s = cpu_now() - c0;
          o.ok = false;
          std::fprintf(stderr, "  %s / %s frame %d: %s\n", variants[vi].name.c_str(), motion.name.c_str(), f, e.what());
        }
        res[vi][static_cast<size_t>(m)].push_back(o);
      }
    }
    std::fprintf(stderr, ".");
  }
  std::fprintf(stderr, " %s %s done\n", rig.key.c_str(), cond.key.c_str());
  return res;
}

}  // namespace bench
