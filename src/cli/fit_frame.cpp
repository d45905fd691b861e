#include "fit_frame.hpp"

#include <cmath>

namespace mvcli {

struct FrameFitter::Impl {
  mvfit_fitter* fitter = nullptr;
  int fits = 0;
  ~Impl() { mvfit_fitter_free(fitter); }
};

FrameFitter::FrameFitter(const mvfit_model* model, const mvfit_layout* layout, const InputArgs& in)
    : impl_(std::make_unique<Impl>()) {
  mvfit_fitter_options o = MVFIT_FITTER_OPTIONS_INIT;
  o.robust_triangulation = in.robust ? 1 : 0;
  // A take is one person: estimate the shape over the first frames, then hold it.
  o.shape_frames = kShapeFrames;
  check(mvfit_fitter_new(&impl_->fitter, model, &o), kInternal, "fitter");
  check(mvfit_fitter_set_layout(impl_->fitter, layout), kInput, "layout for this model");
  check(mvfit_fitter_set_param(impl_->fitter, MVFIT_PARAM_MIN_CONFIDENCE, in.min_confidence), kUsage,
        "--min-confidence");
}

FrameFitter::~FrameFitter() = default;

const mvfit_fitter* FrameFitter::handle() const { return impl_->fitter; }
int FrameFitter::fits() const { return impl_->fits; }

bool FrameFitter::fit(FrameResult& r, bool cold) {
  const size_t K = r.tri.size();
  std::vector<double> pts(3 * K, 0.0), conf(K, 0.0);
  for (size_t k = 0; k < K; ++k)
    if (r.tri[k].status == MVFIT_TRI_OK) {
      for (int c = 0; c < 3; ++c) pts[3 * k + c] = r.points3d[3 * k + c];
      conf[k] = r.tri[k].confidence;
    }
  mvfit_fitter* f = impl_->fitter;
  if (cold) check(mvfit_fitter_set_param(f, MVFIT_PARAM_WARM_START, 0), kInternal, "fitter");
  mvfit_fit_result* res = nullptr;
  const int rc = mvfit_fitter_fit_3d(&res, f, pts.data(), conf.data(), K);
  const std::string message = rc ? user_message(mvfit_error_last()) : "";
  if (cold) check(mvfit_fitter_set_param(f, MVFIT_PARAM_WARM_START, 1), kInternal, "fitter");
  ResultPtr owned(res);
  if (rc != MVFIT_OK && rc != MVFIT_ESOLVER) {
    r.skip_reason = "fit failed: " + message;
    return false;
  }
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
    r.skip_reason = "solver failed: " + message;
    return false;
  }
  r.shape_final = sum.shape_held != 0;
  r.result = std::move(owned);
  r.fitted = true;
  ++impl_->fits;
  return true;
}

}  // namespace mvcli
