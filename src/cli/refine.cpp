#include "refine.hpp"

#include <algorithm>

namespace mvcli {

namespace {

// Frames re-refined at the start of each window after the first, so the seam
// between windows is smoothed from both sides.
constexpr size_t kOverlap = 30;

}  // namespace

struct TakeRefiner::Impl {
  mvfit_take* take = nullptr;
  size_t window = 0;      // 0: everything at the end
  size_t done = 0;        // frames already final
  size_t refined_to = 0;  // frames refined at least once
  size_t views = 0, keypoints = 0;
  ~Impl() { mvfit_take_free(take); }
};

TakeRefiner::TakeRefiner(const mvfit_fitter* fitter, const mvfit_rig* rig, const InputArgs& in, double fps)
    : impl_(std::make_unique<Impl>()) {
  mvfit_take_options o = MVFIT_TAKE_OPTIONS_INIT;
  o.fps = fps;
  check(mvfit_take_new(&impl_->take, fitter, rig, &o), kInternal, "take refinement");
  for (int p : {MVFIT_TAKE_PARAM_POSE_VELOCITY, MVFIT_TAKE_PARAM_POSE_ACCELERATION, MVFIT_TAKE_PARAM_TRANS_VELOCITY,
                MVFIT_TAKE_PARAM_TRANS_ACCELERATION}) {
    double v = 0;
    check(mvfit_take_get_param(&v, impl_->take, p), kInternal, "take parameter");
    check(mvfit_take_set_param(impl_->take, p, v * in.smooth), kUsage, "--smooth");
  }
  if (in.learn_offsets)
    check(mvfit_take_set_param(impl_->take, MVFIT_TAKE_PARAM_LEARN_OFFSETS, 1), kInternal, "--learn-offsets");
  impl_->window = in.refine_window > 0 ? static_cast<size_t>(in.refine_window) : 0;
  if (impl_->window > 0 && impl_->window <= kOverlap) die(kUsage, "--refine-window must be 0 or more than 30 frames");
  size_t nc = 0;
  check(mvfit_rig_camera_count(&nc, rig), kInternal, "rig");
  impl_->views = nc;
}

TakeRefiner::~TakeRefiner() = default;

void TakeRefiner::add(const mvfit_fit_result* fit, const std::vector<double>& kp2d) {
  const size_t k = impl_->views ? kp2d.size() / (3 * impl_->views) : 0;
  check(mvfit_take_add_frame(impl_->take, fit, fit ? kp2d.data() : nullptr, fit ? impl_->views : 0, fit ? k : 0),
        kInternal, "take refinement");
}

size_t TakeRefiner::step(bool end) {
  Impl& m = *impl_;
  size_t first = 0, total = 0;
  check(mvfit_take_frames(&first, &total, m.take), kInternal, "take refinement");
  const size_t pending = total - m.done;
  if (pending == 0 || (!end && (m.window == 0 || pending < m.window))) return 0;
  // Refine from the overlap before the first pending frame (already final but
  // still held) to the newest; the shape is estimated in the first window only.
  const size_t from = m.done >= kOverlap ? std::max(first, m.done - kOverlap) : first;
  int rc = mvfit_take_refine(nullptr, m.take, from, total - from);
  if (rc == MVFIT_ENODATA) {  // nothing but gaps so far: nothing to refine
    const size_t n = total - m.done;
    m.done = total;
    return n;
  }
  check(rc, kInternal, "take refinement");
  if (m.done == 0) check(mvfit_take_hold_shape(m.take), kInternal, "take refinement");
  // All but the newest overlap are final (the next window re-refines those).
  const size_t final_to = end ? total : total - kOverlap;
  const size_t n = final_to - m.done;
  m.done = final_to;
  return n;
}

void TakeRefiner::apply(size_t i, FrameResult& r) {
  mvfit_fit_result* res = nullptr;
  check(mvfit_take_result(&res, impl_->take, i), kInternal, "refined frame");
  r.result.reset(res);
  r.shape_final = true;  // one shape for the take, estimated in the first window
}

// The next window re-refines the overlap before the first pending frame, so
// those stay held.
void TakeRefiner::release(size_t i) {
  check(mvfit_take_release(impl_->take, i > kOverlap ? i - kOverlap : 0), kInternal, "take refinement");
}

std::vector<double> masked_observations(const std::vector<double>& kp2d, const FrameResult& r, size_t views) {
  std::vector<double> out = kp2d;
  const size_t k = r.tri.size();
  for (size_t v = 0; v < views; ++v)
    for (size_t i = 0; i < k; ++i)
      if (r.tri[i].status != MVFIT_TRI_OK || !(r.tri[i].view_mask >> v & 1u)) out[(v * k + i) * 3 + 2] = 0.0;
  return out;
}

}  // namespace mvcli
