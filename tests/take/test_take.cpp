// The whole-take refinement: its derivatives against finite differences, the
// assembled sparse Hessian against the exact one at a zero-residual point,
// CHOLMOD's solve against a dense one, a noisy synthetic take made more
// accurate than its per-frame fits, windows, gaps, and bad input.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "common/random_model.hpp"
#include "core/cholmod/sparse_cholesky.hpp"
#include "core/common/error.hpp"
#include "core/fit/fit_2d.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/layout/layout.hpp"
#include "io/npz/default_model.hpp"
#include "core/take/block_banded_cholesky.hpp"
#include "core/take/take.hpp"
#include "fit/synth.hpp"
#include "take/take_fd.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::take;

namespace {

const Model& small_model() {
  static const Model m = testing::make_random_model({240, 4, 9, false, 0.0, 0.02, {}});
  return m;
}

// A few frames of a small random model with 3D targets and 2D observations
// near (or, with exact, at) the model's keypoints for the frames' own poses.
struct SmallTake {
  fit::FitLayout layout = fit::joints_layout(small_model());
  Rig rig = synth::make_rig(3);
  fit::BuiltinPosePrior prior;
  std::vector<TakeFrame> frames;
  std::vector<double> betas{0.2, -0.1, 0.3, 0.05};
  SmallTake(int n, bool exact, uint64_t seed) {
    testing::TestRng rng(seed);
    fit::ModelKeypoints kp(small_model(), layout, 4);
    fit::KeypointEval ev = kp.make_eval();
    const int k = layout.size();
    for (int f = 0; f < n; ++f) {
      TakeFrame t;
      t.has_data = f != 2;  // frame 2 is a gap
      t.pose.assign(72, 0.0);
      for (int i = 0; i < 72; ++i) t.pose[i] = 0.3 * std::sin(0.7 * i + 0.3 * f) * (i < 3 ? 1.0 : 0.5);
      for (int c = 0; c < 3; ++c) t.trans[c] = 0.1 * c + 0.02 * f;
      const fit::JointLimits& lim = fit::default_joint_limits();
      for (int i = 3; i < 72; ++i) t.pose[i] = std::clamp(t.pose[i], lim.lower[i] + 0.05, lim.upper[i] - 0.05);
      kp.evaluate(betas.data(), t.pose.data(), t.trans, false, ev);
      t.target = ev.points;
      t.conf.assign(static_cast<size_t>(k), 1.0);
      t.obs.num_keypoints = k;
      for (int v = 0; v < rig.size(); ++v) t.obs.cameras.push_back(&rig[v]);
      t.obs.obs.assign(static_cast<size_t>(3 * k * rig.size()), 0.0);
      for (int v = 0; v < rig.size(); ++v)
        for (int i = 0; i < k; ++i) {
          Eigen::Vector2d px;
          if (!rig[v].project(ev.points.row(i).transpose(), &px)) continue;
          double* o = &t.obs.obs[(static_cast<size_t>(v) * k + i) * 3];
          o[0] = px.x() + (exact ? 0.0 : rng.uniform(-20, 20));
          o[1] = px.y() + (exact ? 0.0 : rng.uniform(-20, 20));
          o[2] = rng.uniform(0.3, 1.0);
        }
      if (!exact) {
        for (int i = 0; i < k; ++i)
          for (int c = 0; c < 3; ++c) t.target(i, c) += rng.uniform(-0.03, 0.03);
        for (double& p : t.pose) p += rng.uniform(-0.05, 0.05);  // the start is off the data
      }
      frames.push_back(t);
    }
  }
};

TakeOptions small_options(double prior) {
  TakeOptions o;
  o.fps = 25;
  o.pose_prior = prior;
  o.pose_velocity = 3e-3;
  o.pose_acceleration = 2e-5;
  o.trans_velocity = 1e-5;
  o.trans_acceleration = 1e-7;
  o.reprojection = 0.2;
  o.reprojection_sigma_px = 10;
  o.keypoint_sigma_mm = 30;
  o.threads = 2;
  return o;
}

// The dense symmetric matrix of pattern values.
Eigen::MatrixXd dense_of(const SparsePattern& p, const std::vector<double>& v) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(p.n, p.n);
  for (int j = 0; j < p.n; ++j)
    for (int k = p.colptr[static_cast<size_t>(j)]; k < p.colptr[static_cast<size_t>(j) + 1]; ++k) {
      const int i = p.rowind[static_cast<size_t>(k)];
      a(i, j) = a(j, i) = v[static_cast<size_t>(k)];
    }
  return a;
}

// Gradient against central differences of the value, for a window in the
// middle (context frames on both sides), the shape free or held.
void test_gradient(void**) {
  for (bool free_shape : {true, false}) {
    SmallTake st(7, false, 3);
    TakeProblem p(small_model(), st.layout, st.prior, small_options(1.0), 4);
    p.setup(st.frames, 2, 5, free_shape, st.betas);
    double scale = 1;
    const double worst = take_test::gradient_error(p, &scale);
    std::printf("take gradient (shape %s, n = %d): max |analytic - FD| = %.3g (scale %.3g)\n",
                free_shape ? "free" : "held", p.n(), worst, scale);
    assert_true(worst < 1e-6 * scale);
  }
}

// At a point where every data residual is zero, Gauss-Newton's Hessian is the
// exact one (the Cauchy losses' curvature terms vanish with the residuals, and
// the priors and smoothness terms enter exactly): the assembled sparse matrix
// must equal finite differences of the gradient, entry by entry, including the
// couplings between frames and with the shape.
void test_hessian_at_zero_residual(void**) {
  SmallTake st(6, true, 5);
  TakeProblem p(small_model(), st.layout, st.prior, small_options(1.0), 4);
  p.setup(st.frames, 1, 5, true, st.betas);
  std::vector<double> x, g(static_cast<size_t>(p.n())), h(static_cast<size_t>(p.pattern().nnz()));
  p.initial_point(x);
  p.derivatives(x.data(), g.data(), h.data());
  const Eigen::MatrixXd a = dense_of(p.pattern(), h);
  Eigen::MatrixXd fd(p.n(), p.n());
  std::vector<double> gp(g.size()), gm(g.size()), hv(h.size());
  for (int i = 0; i < p.n(); ++i) {
    std::vector<double> xp = x, xm = x;
    const double e = 1e-6;
    xp[static_cast<size_t>(i)] += e;
    xm[static_cast<size_t>(i)] -= e;
    p.derivatives(xp.data(), gp.data(), hv.data());
    p.derivatives(xm.data(), gm.data(), hv.data());
    for (int j = 0; j < p.n(); ++j) fd(j, i) = (gp[static_cast<size_t>(j)] - gm[static_cast<size_t>(j)]) / (2 * e);
  }
  const double err = (a - fd).cwiseAbs().maxCoeff(), scale = fd.cwiseAbs().maxCoeff();
  // Nothing outside the pattern: the pattern's zeros are zeros of the exact Hessian.
  double outside = 0;
  for (int j = 0; j < p.n(); ++j)
    for (int i = 0; i < p.n(); ++i)
      if (a(i, j) == 0.0 && std::abs(fd(i, j)) > outside) {
        outside = std::abs(fd(i, j));
        if (std::getenv("TAKE_DEBUG")) std::printf("  outside (%d, %d) = %g\n", i, j, fd(i, j));
      }
  std::printf("take Hessian at zero residual: max |assembled - FD| = %.3g (scale %.3g), largest FD entry outside the pattern %.3g\n",
              err, scale, outside);
  assert_true(err < 1e-5 * scale);
  assert_true(outside < 1e-5 * scale);
}

// CHOLMOD's solution of the damped system equals a dense Cholesky's.
void test_cholmod_equals_dense(void**) {
  SmallTake st(8, false, 7);
  TakeProblem p(small_model(), st.layout, st.prior, small_options(1.0), 4);
  p.setup(st.frames, 0, 8, true, st.betas);
  std::vector<double> x, g(static_cast<size_t>(p.n())), h(static_cast<size_t>(p.pattern().nnz()));
  p.initial_point(x);
  p.derivatives(x.data(), g.data(), h.data());
  for (int j = 0; j < p.n(); ++j) h[static_cast<size_t>(p.pattern().colptr[static_cast<size_t>(j)])] += 1e-3;
  SparseCholesky chol;
  chol.analyze(p.pattern());
  assert_true(chol.factorize(h.data()));
  std::vector<double> sol(g.size());
  chol.solve(g.data(), sol.data());
  const Eigen::MatrixXd a = dense_of(p.pattern(), h);
  const Eigen::VectorXd want = a.llt().solve(Eigen::Map<const Eigen::VectorXd>(g.data(), p.n()));
  const double err = (Eigen::Map<const Eigen::VectorXd>(sol.data(), p.n()) - want).norm() / want.norm();
  std::printf("CHOLMOD vs dense Cholesky (n = %d, nnz = %d, L %.0f entries): relative difference %.3g\n", p.n(),
              p.pattern().nnz(), chol.factor_nonzeros(), err);
  assert_true(err < 1e-10);
  // The block-banded factorization (the solver's default) on the same system:
  // the pattern declares the frames as blocks and the shape as the tail.
  BlockBandedCholesky banded;
  banded.analyze(p.pattern());
  assert_int_equal(banded.tail(), 4);
  assert_true(banded.factorize(h.data()));
  banded.solve(g.data(), sol.data());
  const double err_b = (Eigen::Map<const Eigen::VectorXd>(sol.data(), p.n()) - want).norm() / want.norm();
  std::printf("block-banded vs dense Cholesky (band %d): relative difference %.3g\n", banded.band(), err_b);
  assert_true(err_b < 1e-10);
  // An indefinite matrix is reported, not solved.
  std::vector<double> bad = h;
  bad[static_cast<size_t>(p.pattern().colptr[3])] = -1.0;
  assert_false(chol.factorize(bad.data()));
}

// A noisy synthetic take on the embedded model: a smooth motion through the
// test poses, 2 px detector noise, every fifth frame with a confident 60 px
// outlier in one view, per-frame fits at the library's defaults. The take
// refinement must lower the 24-joint and keypoint errors against the truth,
// keep every pose within the joint limits, and give one shape.
struct Motion {
  std::vector<synth::Truth> truth;
};

Motion smooth_motion(int n) {
  const std::vector<synth::Truth> keys = synth::make_truths(6, 31);
  Motion m;
  for (int f = 0; f < n; ++f) {
    const double u = 5.0 * f / (n - 1);
    const int a = std::min(4, static_cast<int>(u));
    const double s = u - a, w = 0.5 - 0.5 * std::cos(M_PI * s);
    synth::Truth t = keys[0];
    for (int i = 3; i < 72; ++i) t.pose[i] = (1 - w) * keys[a].pose[i] + w * keys[a + 1].pose[i];
    t.pose[0] = 0.0;
    t.pose[1] = 0.6 + 0.4 * f / n;  // slowly turning
    t.pose[2] = 0.0;
    t.trans[0] = 0.3 * std::sin(0.02 * f);
    t.trans[2] = 0.01 * f;
    m.truth.push_back(t);
  }
  return m;
}

// Per-frame fits of a motion (2 px noise, a confident 60 px outlier in every
// fifth frame), then the take refinement: mean keypoint and 24-joint errors
// against the truth before and after, over all frames and over [near0, near1).
// plant(f, obs) may change frame f's detections further; watch: keypoints
// whose mean error is also reported (w0 per frame, w1 refined).
struct TakeRun {
  RefineReport rep;
  double kp0 = 0, kp1 = 0, j0 = 0, j1 = 0, near_j0 = 0, near_j1 = 0, w0 = 0, w1 = 0;
  int frames = 0;
};

TakeRun run_take(const Motion& mo, const TakeOptions& o, int near0 = 0, int near1 = 0,
                 const std::function<void(int, std::vector<double>&)>& plant = {},
                 const std::vector<int>& watch = {}, bool with_2d = true) {
  const Model& m = io::default_model();
  auto model = std::shared_ptr<const Model>(&m, [](const Model*) {});
  const fit::FitLayout layout = fit::from_layout(builtin_layout("BODY_25"), m);
  const Rig rig = synth::make_rig(4);
  Triangulator tri(rig);
  fit::Fitter fitter(m, fit::FitOptions{});
  fitter.set_layout(layout);
  fit::ModelKeypoints kp(m, layout, 10), joints(m, fit::joints_layout(m), 10);
  Take take(model, layout, std::make_shared<fit::BuiltinPosePrior>(), with_2d ? rig.cameras() : std::vector<Camera>{},
            o, 10);
  testing::TestRng rng(11);
  std::vector<fit::FitResult> per_frame;
  for (size_t f = 0; f < mo.truth.size(); ++f) {
    std::vector<double> obs = synth::project(rig, synth::truth_keypoints(kp, mo.truth[f]), 2.0, rng);
    if (f % 5 == 0) obs[3 * (2 * 25 + 4)] += 60.0;  // view 2, right wrist
    if (plant) plant(static_cast<int>(f), obs);
    per_frame.push_back(fit::fit_2d(fitter, tri, obs.data(), layout.size()));
    take.add_frame(&per_frame.back(), with_2d ? obs.data() : nullptr, true);
  }
  TakeRun out;
  out.rep = take.refine(0, take.num_frames());
  auto err = [&](fit::ModelKeypoints& which, const fit::FitResult& r, const synth::Truth& t) {
    fit::KeypointEval a = which.make_eval(), b = which.make_eval();
    which.evaluate(r.betas.data(), r.pose.data(), r.trans, false, a);
    which.evaluate(t.betas.data(), t.pose, t.trans, false, b);
    return (a.points - b.points).rowwise().norm().mean();
  };
  auto watched = [&](const fit::FitResult& r, const synth::Truth& t) {
    fit::KeypointEval a = kp.make_eval(), b = kp.make_eval();
    kp.evaluate(r.betas.data(), r.pose.data(), r.trans, false, a);
    kp.evaluate(t.betas.data(), t.pose, t.trans, false, b);
    double e = 0.0;
    for (int i : watch) e += (a.points.row(i) - b.points.row(i)).norm() / static_cast<double>(watch.size());
    return e;
  };
  const int n = static_cast<int>(mo.truth.size());
  out.frames = n;
  for (int f = 0; f < n; ++f) {
    const fit::FitResult r = take.result(static_cast<size_t>(f));
    assert_true(r.ok());
    assert_true(fit::within_limits(fit::default_joint_limits(), r.pose.data(), 1e-9));
    const fit::FitResult& p = per_frame[static_cast<size_t>(f)];
    const synth::Truth& t = mo.truth[static_cast<size_t>(f)];
    out.kp0 += err(kp, p, t) / n;
    out.kp1 += err(kp, r, t) / n;
    if (!watch.empty()) {
      out.w0 += watched(p, t) / n;
      out.w1 += watched(r, t) / n;
    }
    const double e0 = err(joints, p, t), e1 = err(joints, r, t);
    out.j0 += e0 / n;
    out.j1 += e1 / n;
    if (f >= near0 && f < near1) {
      out.near_j0 += e0 / (near1 - near0);
      out.near_j1 += e1 / (near1 - near0);
    }
  }
  return out;
}

void test_refinement_lowers_error(void**) {
  TakeOptions o;
  o.fps = 30;
  const TakeRun r = run_take(smooth_motion(60), o);
  std::printf("take refinement (%d frames): %d iterations, %d factorizations (%.1f ms), evaluations %.1f ms, "
              "%.0f -> %.0f, %.1f ms (%s); keypoints %.2f -> %.2f mm, 24 joints %.2f -> %.2f mm\n",
              r.frames, r.rep.iterations, r.rep.factorizations, 1e3 * r.rep.factor_seconds,
              1e3 * r.rep.eval_seconds, r.rep.f0, r.rep.f, 1e3 * r.rep.seconds, r.rep.stop.c_str(), 1e3 * r.kp0,
              1e3 * r.kp1, 1e3 * r.j0, 1e3 * r.j1);
  assert_true(r.rep.f < r.rep.f0);
  // Measured at the defaults (2026-12-18, the 2D term carrying the data): keypoints 5.37 -> 3.48 mm, joints
  // 14.39 -> 6.63 mm (with the 3D term at full weight and reprojection 0.1, 2026-12-17: 5.45 -> 4.43, 14.42 -> 8.34).
  assert_true(r.kp1 < 0.92 * r.kp0);
  assert_true(r.j1 < 0.95 * r.j0);
}

// A detector that puts the right elbow and wrist 11 px off in one of the four
// views, confidently, in every frame: below the robust triangulation's 15 px,
// so the triangulated points keep a quarter of it (~1 cm). With the 2D term
// carrying the data (the defaults: TakeOptions::keypoints_with_2d) that view's
// detections are weighed against the three that agree, per view and with the
// robust loss; with the triangulated points at full weight (the defaults
// before 2026-12-18) the refined arm follows the bias.
void test_detections_carry_the_data(void**) {
  const std::vector<int> arm = {3, 4};  // BODY_25 RElbow, RWrist
  auto plant = [&](int, std::vector<double>& obs) {
    for (int k : arm) {
      obs[3 * (1 * 25 + k)] += 9.0;  // view 1
      obs[3 * (1 * 25 + k) + 1] += 7.0;
    }
  };
  TakeOptions now;
  now.fps = 30;
  TakeOptions before = now;
  before.keypoints_with_2d = 1.0;
  before.reprojection = 0.1;
  const Motion mo = smooth_motion(60);
  const TakeRun a = run_take(mo, now, 0, 0, plant, arm), b = run_take(mo, before, 0, 0, plant, arm);
  std::printf("an 11 px bias in one view (right elbow, wrist): per frame %.2f mm; refined %.2f mm (2D term "
              "carries the data) / %.2f mm (3D term at full weight); keypoints %.2f / %.2f mm, 24 joints "
              "%.2f / %.2f mm\n",
              1e3 * a.w0, 1e3 * a.w1, 1e3 * b.w1, 1e3 * a.kp1, 1e3 * b.kp1, 1e3 * a.j1, 1e3 * b.j1);
  // Measured (2026-12-18): per frame 15.0 mm, refined 12.3 mm at the defaults (10.9 with keypoints_with_2d
  // 0.03), 14.5 mm with the 3D term at full weight; the bound halfway between.
  assert_true(a.w1 < 13.4e-3);
  assert_true(b.w1 > 13.4e-3);
  assert_true(a.kp1 < b.kp1);
  assert_true(a.j1 < b.j1 + 0.5e-3);
}

// A take of 3D keypoints only (no cameras): nothing is in the 2D term, so
// every keypoint keeps the 3D term's whole weight whatever keypoints_with_2d
// says, and the refinement still lowers the error.
void test_3d_only_keeps_the_3d_term(void**) {
  TakeOptions o;
  o.fps = 30;
  const Motion mo = smooth_motion(40);
  const TakeRun a = run_take(mo, o, 0, 0, {}, {}, false);
  o.keypoints_with_2d = 1.0;
  const TakeRun b = run_take(mo, o, 0, 0, {}, {}, false);
  std::printf("3D keypoints only: keypoints %.2f -> %.2f mm, 24 joints %.2f -> %.2f mm\n", 1e3 * a.kp0, 1e3 * a.kp1,
              1e3 * a.j0, 1e3 * a.j1);
  // Equal up to the threads' summation order (a scaled 3D term moves them by millimetres).
  assert_true(std::abs(a.kp1 - b.kp1) < 1e-6 && std::abs(a.j1 - b.j1) < 1e-6);
  assert_true(a.kp1 < a.kp0 && a.j1 < a.j0);
}

// A cut: from frame 30 on the same motion 1.2 m further along x and turned by
// 1.2 rad (an edited take). With the default cut speeds the smoothness terms
// stop at the cut, so the frames around it refine as well as the rest; with
// cuts off they are bent towards each other across the jump.
void test_cut(void**) {
  Motion mo = smooth_motion(60);
  for (size_t f = 30; f < mo.truth.size(); ++f) {
    mo.truth[f].trans[0] += 1.2;
    mo.truth[f].pose[1] += 1.2;
  }
  TakeOptions o;
  o.fps = 30;
  const TakeRun cut = run_take(mo, o, 26, 34);
  o.cut_speed = o.cut_turn = 0.0;
  const TakeRun smooth = run_take(mo, o, 26, 34);
  std::printf("a cut at frame 30: 24 joints per frame %.2f mm, refined %.2f mm (cuts) / %.2f mm (no cuts); "
              "frames 26-33: %.2f -> %.2f / %.2f mm\n",
              1e3 * cut.j0, 1e3 * cut.j1, 1e3 * smooth.j1, 1e3 * cut.near_j0, 1e3 * cut.near_j1,
              1e3 * smooth.near_j1);
  assert_true(cut.j1 < 0.95 * cut.j0);
  assert_true(cut.near_j1 < cut.near_j0);
  assert_true(cut.near_j1 < 0.5 * smooth.near_j1);
}

// Windows: refining frame ranges one after the other (shape held after the
// first), releasing what is done, gives results close to a whole-take refine;
// released frames cannot be read; gaps are filled.
void test_windows_and_gaps(void**) {
  SmallTake st(12, false, 9);
  auto model = std::shared_ptr<const Model>(&small_model(), [](const Model*) {});
  TakeOptions o = small_options(1.0);
  // Both solved to convergence, so that only the windows differ: at the
  // default 3 rounds of 3 steps this tiny, very noisy take is far from
  // converged and the two stop up to 13 mm apart, depending on the schedule
  // (4.5 mm with main's CG steps; 12 rounds of 20 + 10 steps: 3.2 mm).
  o.irls_rounds = 8;
  o.max_iter = 10;
  o.later_max_iter = 5;
  // The windowed take holds the shape of its first 6 frames: with the default
  // shape prior (100) this tiny take's half-take shape is 5.1 mm off the whole
  // take's; at stage 2's 300 (the default when this bound was measured) 3.05 mm.
  // The test is about the windows, so the prior stays where it was measured.
  o.shape = 300;
  Take whole(model, st.layout, std::make_shared<fit::BuiltinPosePrior>(), st.rig.cameras(), o, 4);
  Take win(model, st.layout, std::make_shared<fit::BuiltinPosePrior>(), st.rig.cameras(), o, 4);
  for (const TakeFrame& t : st.frames) {
    fit::FitResult r;
    r.target = t.target;
    r.target_conf = t.conf;
    r.betas = st.betas;
    r.pose = t.pose;
    std::memcpy(r.trans, t.trans, sizeof r.trans);
    const bool gap = !t.has_data;
    std::vector<double> kp2d = t.obs.obs;
    whole.add_frame(gap ? nullptr : &r, kp2d.data(), true);
    win.add_frame(gap ? nullptr : &r, kp2d.data(), true);
  }
  assert_false(whole.has_data(2));
  whole.refine(0, 12);
  win.refine(0, 6);
  win.hold_shape();
  win.release(5);
  win.refine(5, 12);
  double worst = 0;
  for (size_t f = 5; f < 12; ++f) {
    const fit::FitResult a = whole.result(f), b = win.result(f);
    worst = std::max(worst, (a.keypoints - b.keypoints).rowwise().norm().maxCoeff());
  }
  std::printf("windows vs whole take: largest keypoint difference %.2f mm\n", 1e3 * worst);
  assert_true(worst < 0.004);  // measured 3.05 mm: the window boundaries and the held shape differ
  const fit::FitResult gap = whole.result(2);
  assert_false(gap.ok());
  assert_int_equal(gap.keypoints_used, 0);
  assert_true(gap.keypoints.allFinite());
  try {
    (void)win.result(1);  // released
    fail_msg("a released frame was readable");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::inval));
  }
}

void test_bad_input(void**) {
  SmallTake st(3, true, 2);
  auto model = std::shared_ptr<const Model>(&small_model(), [](const Model*) {});
  Take t(model, st.layout, std::make_shared<fit::BuiltinPosePrior>(), {}, small_options(1.0), 4);
  auto expect = [](Errc code, auto&& f) {
    try {
      f();
      fail_msg("no error");
    } catch (const Error& e) {
      assert_int_equal(static_cast<int>(e.code()), static_cast<int>(code));
    }
  };
  fit::FitResult r;
  r.target = MatX3::Zero(5, 3);  // another layout's size
  r.target_conf.assign(5, 1.0);
  r.betas = st.betas;
  expect(Errc::shape, [&] { t.add_frame(&r, nullptr, true); });
  r.target = st.frames[0].target;
  r.target_conf = st.frames[0].conf;
  r.betas = {1.0};
  expect(Errc::shape, [&] { t.add_frame(&r, nullptr, true); });
  r.betas = st.betas;
  r.pose.assign(71, 0.0);  // not the model's 3J
  expect(Errc::shape, [&] { t.add_frame(&r, nullptr, true); });
  r.pose = st.frames[0].pose;
  r.pose[7] = NAN;
  expect(Errc::nonfinite, [&] { t.add_frame(&r, nullptr, true); });
  t.add_frame(nullptr, nullptr, true);  // gaps only
  t.add_frame(nullptr, nullptr, true);
  expect(Errc::nodata, [&] { t.refine(0, 2); });
  expect(Errc::inval, [&] { t.refine(1, 5); });
  expect(Errc::inval, [&] { t.refine(1, 1); });
  TakeOptions bad = small_options(1.0);
  bad.fps = 0;
  expect(Errc::inval, [&] { Take(model, st.layout, std::make_shared<fit::BuiltinPosePrior>(), {}, bad, 4); });
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gradient),
      cmocka_unit_test(test_hessian_at_zero_residual),
      cmocka_unit_test(test_cholmod_equals_dense),
      cmocka_unit_test(test_refinement_lowers_error),
      cmocka_unit_test(test_detections_carry_the_data),
      cmocka_unit_test(test_3d_only_keeps_the_3d_term),
      cmocka_unit_test(test_cut),
      cmocka_unit_test(test_windows_and_gaps),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
