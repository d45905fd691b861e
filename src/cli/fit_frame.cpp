#include "fit_frame.hpp"

#include <cmath>

namespace mvcli {

struct FrameFitter::Impl {
  mvfit_fitter* fitter = nullptr;
  ~Impl() { mvfit_fitter_free(fitter); }
};

FrameFitter::FrameFitter(const mvfit_model* model, const mvfit_layout* layout, const mvfit_rig* rig,
                         const InputArgs& in)
    : impl_(std::make_unique<Impl>()) {
  (void)rig;
  mvfit_fitter_options o = MVFIT_FITTER_OPTIONS_INIT;
  o.robust_triangulation = in.robust ? 1 : 0;
  // A take is one person: estimate the shape over the first frames, then hold it.
  o.shape_frames = 10;
  check(mvfit_fitter_new(&impl_->fitter, model, &o), kInternal, "fitter");
  check(mvfit_fitter_set_layout(impl_->fitter, layout), kInput, "layout for this model");
  check(mvfit_fitter_set_param(impl_->fitter, MVFIT_PARAM_MIN_CONFIDENCE, in.min_confidence), kUsage,
        "--min-confidence");
}

FrameFitter::~FrameFitter() = default;

const mvfit_fitter* FrameFitter::handle() const { return impl_->fitter; }

const mvfit_fit_result* FrameFitter::last() const {
  const mvfit_fit_result* r = nullptr;
  check(mvfit_fitter_last_result(&r, impl_->fitter), kInternal, "fit result");
  return r;
}

bool FrameFitter::fit(const std::vector<double>& kp2d, FrameResult& r) {
  (void)kp2d;
  // Fit against exactly the triangulation the outputs report.
  const size_t K = r.tri.size();
  std::vector<double> pts(3 * K, 0.0), conf(K, 0.0);
  for (size_t k = 0; k < K; ++k)
    if (r.tri[k].status == MVFIT_TRI_OK) {
      for (int c = 0; c < 3; ++c) pts[3 * k + c] = r.points3d[3 * k + c];
      conf[k] = r.tri[k].confidence;
    }
  int rc = mvfit_fitter_fit_3d(nullptr, impl_->fitter, pts.data(), conf.data(), K);
  const mvfit_fit_result* res = nullptr;
  if (rc != MVFIT_OK && rc != MVFIT_ESOLVER) {
    r.skip_reason = std::string("fit failed: ") + mvfit_error_last()->message;
    return false;
  }
  check(mvfit_fitter_last_result(&res, impl_->fitter), kInternal, "fit result");
  mvfit_fit_summary sum;
  check(mvfit_fit_result_summary(&sum, res), kInternal, "fit summary");
  static const char* names[2] = {"bone_orientation", "shape_pose_translation"};
  for (int s = 0; s < 2; ++s) {
    const auto& st = sum.stage[s];
    StageDiag d;
    d.name = names[s];
    d.status = st.ran ? (st.status_name ? st.status_name : "?") : "skipped";
    d.iterations = st.iterations;
    d.time_ms = 1000.0 * st.seconds;
    if (st.ran)
      d.energies = {{"objective", st.objective}, {"pose_prior", st.terms.pose_prior}, {"bone", st.terms.bone},
                    {"shape", st.terms.shape}, {"keypoints", st.terms.keypoints}, {"temporal", st.terms.temporal}};
    r.stages.push_back(d);
  }
  if (rc == MVFIT_ESOLVER) {
    r.skip_reason = std::string("solver failed: ") + mvfit_error_last()->message;
    return false;
  }
  size_t nb = 0;
  mvfit_fit_result_params(res, nullptr, 0, &nb, nullptr, nullptr);
  r.params.betas.assign(nb, 0.0);
  check(mvfit_fit_result_params(res, r.params.betas.data(), nb, &nb, r.params.pose.data(), r.params.trans.data()),
        kInternal, "fit params");
  check(mvfit_fit_result_easymocap(res, r.Rh, r.Th, nullptr), kInternal, "EasyMocap conversion");
  return true;
}

}  // namespace mvcli
