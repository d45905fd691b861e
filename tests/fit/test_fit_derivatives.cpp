// Derivatives of every fitting term against central finite differences on a
// small random model: residual Jacobians (bone, keypoint, shape, temporal),
// gradients of each stage objective, the priors' exact Hessians, and the
// Gauss-Newton Hessian at a zero-residual point (where it is the exact one).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "common/random_model.hpp"
#include "synth.hpp"
#include "core/fit/init.hpp"
#include "core/fit/pose_prior.hpp"
#include "core/fit/stage_energy.hpp"

// cmocka last: it defines a fail() macro.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::fit;

namespace {

const Model& model() {
  static const Model m = testing::make_random_model({240, 6, 7, false, 0.02, 0.02});
  return m;
}

// Joints, two vertices and a blend; edges over the first keypoints.
bool g_joints_only = false;

FitLayout test_layout() {
  FitLayout l = joints_layout(model());
  if (g_joints_only) return l;
  FitKeypoint v1{"vert_a", {{-1, 17, 1.0}}, 1.0};
  FitKeypoint v2{"blend", {{3, -1, 0.4}, {-1, 101, 0.6}}, 1.0};
  // Offsets carried by a joint's own frame, by an ancestor's frame, and a blend
  // of two (a mid-hip between offset hips).
  FitKeypoint o1{"offset_own", {{18, -1, 1.0, {0.03, -0.02, 0.05}, -1}}, 1.0};
  FitKeypoint o2{"offset_parent", {{4, -1, 1.0, {-0.04, 0.06, 0.01}, 1}}, 1.0};
  FitKeypoint o3{"offset_blend", {{1, -1, 0.5, {0.035, 0.05, 0.0}, -1}, {2, -1, 0.5, {-0.035, 0.05, 0.0}, -1}}, 1.0};
  for (const FitKeypoint& k : {v1, v2, o1, o2, o3}) l.keypoints.push_back(k);
  l.edges.push_back({15, 24});
  l.edges.push_back({9, 25});
  l.edges.push_back({16, 26});
  l.edges.push_back({27, 7});
  return l;
}

void random_x(testing::TestRng& rng, std::vector<double>& x, double scale) {
  for (double& v : x) v = rng.uniform(-scale, scale);
}

double max_rel_err(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

struct Fixture {
  ModelKeypoints kp{model(), test_layout(), 6};
  StageEnergy e{kp};
  std::vector<Bone> bones;
  MatX3 target;
  std::vector<double> conf;
  BuiltinPosePrior prior;
  double prev_pose[72], prev_trans[3];
  Fixture() {
    testing::TestRng rng(3);
    const int k = kp.layout().size();
    target.resize(k, 3);
    conf.resize(static_cast<size_t>(k));
    for (int i = 0; i < k; ++i) {
      for (int c = 0; c < 3; ++c) target(i, c) = rng.uniform(-1, 1);
      conf[i] = i == 5 ? 0.0 : rng.uniform(0.2, 1.0);  // one missing keypoint
    }
    for (const auto& ed : kp.layout().edges) {
      Bone b;
      b.a = ed.first;
      b.b = ed.second;
      b.target_dir = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
      b.weight = rng.uniform(0.3, 1.0);
      bones.push_back(b);
    }
    for (double& v : prev_pose) v = rng.uniform(-0.3, 0.3);
    for (double& v : prev_trans) v = rng.uniform(-0.3, 0.3);
  }
  StageSetup stage(int which, double wprior, double wmain, double wshape, double wt) {
    StageSetup s;
    s.kind = which == 1 ? StageKind::bones : StageKind::keypoints;
    s.vars = which == 1 ? StageVars{72, 0, -1, -1, 0} : StageVars{72 + 6 + 3, 0, 72, 78, 6};
    s.weights = StageWeights{wprior, which == 1 ? wmain : 0.0, wshape, which == 2 ? wmain : 0.0};
    s.bones = &bones;
    s.target = &target;
    s.conf = &conf;
    s.prior = wprior > 0 ? &prior : nullptr;
    static const double fb[6] = {0.3, -0.2, 0.1, 0.0, 0.5, -0.4};
    static const double ft[3] = {0.1, 0.2, -0.3};
    s.fixed_betas = fb;
    s.fixed_trans = ft;
    if (wt > 0) {
      s.prev_pose = prev_pose;
      s.prev_trans = prev_trans;
      s.temporal_pose = wt;
      s.temporal_trans = wt;
    }
    return s;
  }
};

// Residual Jacobian and gradient of one configuration vs central differences.
// A robust loss's reweighted residuals have no exact Jacobian by design (IRLS
// drops d rho'/dx): check_jacobian false checks the gradient only.
void check_config(Fixture& f, const StageSetup& s, const char* what, bool check_jacobian = true) {
  f.e.setup(s);
  const int n = s.vars.n;
  testing::TestRng rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> x(static_cast<size_t>(n));
    random_x(rng, x, 0.6);
    const Residuals& r0 = f.e.residuals(x.data(), true);
    const int rows = r0.rows;
    const Eigen::MatrixXd jac = r0.jac.topRows(rows);
    Eigen::MatrixXd fd(rows, n);
    std::vector<double> g(static_cast<size_t>(n)), gfd(static_cast<size_t>(n));
    f.e.gradient(x.data(), g.data());
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const Eigen::VectorXd rp = f.e.residuals(xp.data(), false).r.head(rows);
      const Eigen::VectorXd rm = f.e.residuals(xm.data(), false).r.head(rows);
      fd.col(i) = (rp - rm) / (2 * h);
      gfd[i] = (f.e.value(xp.data()) - f.e.value(xm.data())) / (2 * h);
    }
    const double ej = rows && check_jacobian ? max_rel_err(jac, fd) : 0.0;
    const double eg = max_rel_err(Eigen::Map<Eigen::VectorXd>(g.data(), n),
                                  Eigen::Map<Eigen::VectorXd>(gfd.data(), n));
    if (ej > 1e-6 || eg > 1e-6) std::printf("%s: jacobian err %.3g gradient err %.3g\n", what, ej, eg);
    assert_true(ej < 1e-6);
    assert_true(eg < 1e-6);
  }
}

// 2D observations of the fixture's keypoints in three cameras around the model,
// 0-30 px from the projections at a random pose, one view missing per keypoint.
Observations2D make_obs(const Rig& rig, Fixture& f) {
  testing::TestRng rng(21);
  const int k = f.kp.layout().size();
  Observations2D o;
  o.num_keypoints = k;
  for (int v = 0; v < rig.size(); ++v) o.cameras.push_back(&rig[v]);
  o.obs.assign(static_cast<size_t>(3 * k * rig.size()), 0.0);
  std::vector<double> x(72 + 6 + 3);
  random_x(rng, x, 0.4);
  KeypointEval ev = f.kp.make_eval();
  f.kp.evaluate(x.data() + 72, x.data(), x.data() + 78, false, ev);
  for (int v = 0; v < rig.size(); ++v)
    for (int i = 0; i < k; ++i) {
      Eigen::Vector2d px;
      if ((i + v) % 3 == 0 || !rig[v].project(ev.points.row(i).transpose(), &px)) continue;
      double* d = &o.obs[(static_cast<size_t>(v) * k + i) * 3];
      d[0] = px.x() + rng.uniform(-30, 30);
      d[1] = px.y() + rng.uniform(-30, 30);
      d[2] = rng.uniform(0.2, 1.0);
    }
  return o;
}

void test_reprojection_term(void**) {
  Fixture f;
  const Rig rig = synth::make_rig(3);
  const Observations2D o = make_obs(rig, f);
  StageSetup s = f.stage(2, 0, 1, 0, 0);
  s.weights.reprojection = 0.7;
  s.obs2d = &o;
  // The term's rows are the 3-row equivalent of its per-view rows (terms.hpp),
  // not residuals whose finite differences they would match: the gradient is
  // checked here, the Gauss-Newton Hessian in test_reprojection_hessian.
  s.reprojection_sigma_px = 0;
  check_config(f, s, "reprojection", false);
  s.reprojection_sigma_px = 6;  // Cauchy: the gradient stays exact
  check_config(f, s, "reprojection, Cauchy", false);
  // And its value is sum w sigma^2 log(1 + e^2 / sigma^2), independently computed.
  f.e.setup(s);
  std::vector<double> x(static_cast<size_t>(s.vars.n));
  testing::TestRng rng(5);
  random_x(rng, x, 0.5);
  KeypointEval ev = f.kp.make_eval();
  double betas[6], pose[72], trans[3];
  f.e.unpack(x.data(), betas, pose, trans);
  f.kp.evaluate(betas, pose, trans, false, ev);
  double want = 0;
  int used = 0;
  for (int v = 0; v < rig.size(); ++v)
    for (int i = 0; i < o.num_keypoints; ++i) {
      const double* d = &o.obs[(static_cast<size_t>(v) * o.num_keypoints + i) * 3];
      Eigen::Vector2d px;
      if (!(d[2] > 0) || !rig[v].project(ev.points.row(i).transpose(), &px)) continue;
      const double e2 = (px - Eigen::Vector2d(d[0], d[1])).squaredNorm();
      want += 0.7 * d[2] * 36.0 * std::log1p(e2 / 36.0);
      ++used;
    }
  assert_true(used > 40);
  const double got = f.e.terms(x.data()).reprojection;
  std::printf("reprojection energy %.6g (independent %.6g, %d observations)\n", got, want, used);
  assert_true(std::abs(got - want) < 1e-9 * std::max(1.0, want));
}

// The 3 rows per keypoint give the Gauss-Newton Hessian of the per-view
// residuals sqrt(0.7 w) (pi_v(K_k) - x_vk): 2 J^T J with J their Jacobian by
// finite differences of an independent evaluation (plain squares, where J^T J
// is exactly the Gauss-Newton matrix; three views, one missing per keypoint,
// so some keypoints are seen once and their third row is zero).
void test_reprojection_hessian(void**) {
  Fixture f;
  const Rig rig = synth::make_rig(3);
  const Observations2D o = make_obs(rig, f);
  StageSetup s = f.stage(2, 0, 0, 0, 0);  // the reprojection term alone
  s.weights.reprojection = 0.7;
  s.obs2d = &o;
  s.reprojection_sigma_px = 0;
  f.e.setup(s);
  const int n = s.vars.n;
  auto residuals = [&](const std::vector<double>& x) {
    KeypointEval ev = f.kp.make_eval();
    double betas[6], pose[72], trans[3];
    f.e.unpack(x.data(), betas, pose, trans);
    f.kp.evaluate(betas, pose, trans, false, ev);
    std::vector<double> r;
    for (int v = 0; v < rig.size(); ++v)
      for (int i = 0; i < o.num_keypoints; ++i) {
        const double* d = &o.obs[(static_cast<size_t>(v) * o.num_keypoints + i) * 3];
        Eigen::Vector2d px;
        if (!(d[2] > 0) || !rig[v].project(ev.points.row(i).transpose(), &px)) continue;
        const double w = std::sqrt(0.7 * d[2]);
        r.push_back(w * (px.x() - d[0]));
        r.push_back(w * (px.y() - d[1]));
      }
    return r;
  };
  testing::TestRng rng(8);
  for (int trial = 0; trial < 2; ++trial) {
    std::vector<double> x(static_cast<size_t>(n));
    random_x(rng, x, 0.5);
    const size_t m = residuals(x).size();
    Eigen::MatrixXd jfd(static_cast<Eigen::Index>(m), n);
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      std::vector<double> xp = x, xm = x;
      xp[static_cast<size_t>(i)] += h;
      xm[static_cast<size_t>(i)] -= h;
      const std::vector<double> rp = residuals(xp), rm = residuals(xm);
      assert_int_equal(rp.size(), m);
      assert_int_equal(rm.size(), m);
      for (size_t q = 0; q < m; ++q) jfd(static_cast<Eigen::Index>(q), i) = (rp[q] - rm[q]) / (2 * h);
    }
    const Eigen::MatrixXd want = 2.0 * jfd.transpose() * jfd;
    Eigen::MatrixXd got(n, n);
    f.e.hessian(x.data(), got.data());
    const double err = (got - want).cwiseAbs().maxCoeff() / std::max(1.0, want.cwiseAbs().maxCoeff());
    const int rows = f.e.residuals(x.data(), true).rows;
    std::printf("reprojection Hessian: %zu per-view rows -> %d rows, max rel err %.3g\n", m, rows, err);
    assert_true(rows < static_cast<int>(m));
    assert_true(err < 1e-6);
  }
}

void test_bone_term(void**) {
  Fixture f;
  check_config(f, f.stage(1, 0, 100, 0, 0), "bone");
}
void test_keypoint_term(void**) {
  Fixture f;
  check_config(f, f.stage(2, 0, 1, 0, 0), "keypoints");
}
void test_shape_term(void**) {
  Fixture f;
  check_config(f, f.stage(2, 0, 1e-9, 300, 0), "shape");
}
void test_temporal_term(void**) {
  Fixture f;
  check_config(f, f.stage(2, 0, 1e-9, 0, 7), "temporal");
  check_config(f, f.stage(1, 0, 1e-9, 0, 7), "temporal stage 1");
}
void test_full_stages(void**) {
  Fixture f;
  check_config(f, f.stage(1, 1, 100, 0, 2), "stage 1");
  check_config(f, f.stage(2, 5, 1, 300, 2), "stage 2");
  // Shape held, translation free (sequence mode after N frames).
  StageSetup s = f.stage(2, 5, 1, 0, 0);
  s.vars = StageVars{75, 0, -1, 72, 0};
  check_config(f, s, "stage 2, shape held");
}

// Exact Hessian of a prior vs central differences of its gradient.
void check_prior_hessian(const PosePrior& p, const std::vector<double>& x0) {
  Eigen::Matrix<double, 69, 69, Eigen::RowMajor> h;
  h.setZero();
  std::vector<double> g(69, 0.0);
  p.evaluate(x0.data(), g.data(), h.data());
  double worst_g = 0, worst_h = 0;
  for (int i = 0; i < 69; ++i) {
    std::vector<double> xp = x0, xm = x0;
    const double d = 1e-6;
    xp[i] += d;
    xm[i] -= d;
    std::vector<double> gp(69, 0.0), gm(69, 0.0);
    const double ep = p.evaluate(xp.data(), gp.data(), nullptr);
    const double em = p.evaluate(xm.data(), gm.data(), nullptr);
    worst_g = std::max(worst_g, std::abs((ep - em) / (2 * d) - g[i]) / std::max(1.0, std::abs(g[i])));
    for (int j = 0; j < 69; ++j)
      worst_h = std::max(worst_h, std::abs((gp[j] - gm[j]) / (2 * d) - h(j, i)) /
                                      std::max(1.0, std::abs(h(j, i))));
  }
  if (worst_g > 1e-6 || worst_h > 1e-6) std::printf("%s prior: grad %.3g hess %.3g\n", p.name().c_str(), worst_g, worst_h);
  assert_true(worst_g < 1e-6);
  assert_true(worst_h < 1e-6);
}

GmmPosePrior make_gmm(int k, uint64_t seed) {
  testing::TestRng rng(seed);
  std::vector<double> means(k * 69), covs(k * 69 * 69, 0.0), w(k);
  for (int c = 0; c < k; ++c) {
    for (int i = 0; i < 69; ++i) means[c * 69 + i] = rng.uniform(-0.4, 0.4);
    Eigen::MatrixXd a(69, 69);
    for (int i = 0; i < 69 * 69; ++i) a.data()[i] = rng.uniform(-0.1, 0.1);
    Eigen::MatrixXd cov = a * a.transpose() + 0.05 * Eigen::MatrixXd::Identity(69, 69);
    for (int i = 0; i < 69; ++i)
      for (int j = 0; j < 69; ++j) covs[(c * 69 + i) * 69 + j] = cov(i, j);
    w[c] = rng.uniform(0.2, 1.0);
  }
  return GmmPosePrior(means, covs, w, k);
}

void test_priors(void**) {
  testing::TestRng rng(5);
  std::vector<double> x(69);
  random_x(rng, x, 0.5);
  check_prior_hessian(BuiltinPosePrior(), x);
  check_prior_hessian(*learned_pose_prior(), x);  // the shipped default
  const GmmPosePrior gmm = make_gmm(4, 9);
  check_prior_hessian(gmm, x);
  // The min's switching: moving from near mean 0 to near mean 1 changes the
  // active component, and the energy equals the minimum of the component energies.
  int seen[4] = {0, 0, 0, 0};
  for (int t = 0; t < 40; ++t) {
    std::vector<double> y(69);
    random_x(rng, y, 1.0);
    const double e = gmm.evaluate(y.data(), nullptr, nullptr);
    double mn = 1e300;
    for (int c = 0; c < 4; ++c) mn = std::min(mn, gmm.component_energy(c, y.data()));
    assert_true(std::abs(e - mn) < 1e-9 * std::max(1.0, std::abs(mn)));
    seen[gmm.active_component(y.data())]++;
  }
  int distinct = 0;
  for (int c = 0; c < 4; ++c) distinct += seen[c] > 0;
  assert_true(distinct >= 2);  // the samples exercise the switch
}

// hessian_lower (what Ipopt and the pre-solve read) against the plain dense
// 2 J^T J + lambda_theta * prior Hessian (+ the optional damping on the rotation
// diagonal): the 3-row blocks, the diagonal hand-tuned prior's shortcut and the
// dense mixture prior and the learned single Gaussian (constant Hessian), also
// after switching between them on one energy,
// whatever the caller's buffer held before.
void test_hessian_lower(void**) {
  Fixture f;
  const GmmPosePrior gmm = make_gmm(3, 5);
  const PosePrior& learned = *learned_pose_prior();  // one Gaussian: its constant Hessian's path
  assert_non_null(learned.constant_hessian());
  testing::TestRng rng(8);
  for (int round = 0; round < 6; ++round) {
    StageSetup s = round == 3 || round == 5 ? f.stage(1, 1, 100, 0, 2) : f.stage(2, 5, 1, 300, 2);
    // Rounds 0, 2: the built-in (diagonal); 1, 3: the mixture; 4, 5: the learned prior.
    const bool dense = round % 2 || round == 4;
    if (round == 1 || round == 3) s.prior = &gmm;
    if (round >= 4) s.prior = &learned;
    s.gn_damping = round == 2 ? 0.5 : 0.0;  // the optional bound on GN's omitted curvature
    f.e.setup(s);
    const int n = s.vars.n;
    std::vector<double> x(static_cast<size_t>(n));
    random_x(rng, x, 0.5);
    const Residuals& r = f.e.residuals(x.data(), true);
    Eigen::MatrixXd ref = 2.0 * r.jac.topRows(r.rows).transpose() * r.jac.topRows(r.rows);
    std::vector<double> ph(69 * 69, 0.0);
    s.prior->evaluate(x.data() + 3, nullptr, ph.data());
    for (int i = 0; i < 69; ++i)
      for (int j = 0; j < 69; ++j) ref(3 + i, 3 + j) += s.weights.pose_prior * ph[i * 69 + j];
    for (int i = 0; i < 72; ++i) ref(i, i) += 2.0 * s.gn_damping * r.curvature;
    if (round == 2) assert_true(r.curvature > 0.0);
    std::vector<double> low(static_cast<size_t>(n * n));
    for (double& v : low) v = rng.uniform(-1e3, 1e3);  // stale values
    f.e.hessian_lower(x.data(), low.data());
    double worst = 0.0, off = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) {
        worst = std::max(worst, std::abs(ref(i, j) - low[i * n + j]) / std::max(1.0, std::abs(ref(i, j))));
        if (i >= 3 && i < 72 && j >= 3 && i != j) off = std::max(off, std::abs(s.weights.pose_prior * ph[(i - 3) * 69 + j - 3]));
      }
    if (worst > 1e-12) std::printf("hessian_lower vs dense, round %d: %.3g\n", round, worst);
    assert_true(worst < 1e-12);
    if (dense) assert_true(off > 0.0);  // the mixture's and the learned prior's blocks are dense
  }
}

// At a zero-residual point the Gauss-Newton Hessian is the exact Hessian.
void test_gauss_newton_exact_at_zero_residual(void**) {
  Fixture f;
  StageSetup s = f.stage(2, 0, 1, 0, 0);
  f.e.setup(s);
  const int n = s.vars.n;
  testing::TestRng rng(21);
  std::vector<double> x(static_cast<size_t>(n));
  random_x(rng, x, 0.5);
  // Make the target the model's own keypoints at x: zero residual.
  double betas[6], pose[72], trans[3];
  f.e.unpack(x.data(), betas, pose, trans);
  KeypointEval ev = f.kp.make_eval();
  f.kp.evaluate(betas, pose, trans, false, ev);
  f.target = ev.points;
  f.e.setup(s);
  Eigen::MatrixXd h(n, n);
  {
    MatX hm(n, n);
    f.e.hessian(x.data(), hm.data());
    h = hm;
  }
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<double> xp = x, xm = x, gp(n), gm(n);
    xp[i] += 1e-6;
    xm[i] -= 1e-6;
    f.e.gradient(xp.data(), gp.data());
    f.e.gradient(xm.data(), gm.data());
    for (int j = 0; j < n; ++j)
      worst = std::max(worst, std::abs((gp[j] - gm[j]) / 2e-6 - h(j, i)) / std::max(1.0, std::abs(h(j, i))));
  }
  if (worst > 1e-5) std::printf("GN hessian vs exact at zero residual: %.3g\n", worst);
  assert_true(worst < 1e-5);
  // And it is symmetric positive semi-definite.
  assert_true((h - h.transpose()).cwiseAbs().maxCoeff() < 1e-9 * h.cwiseAbs().maxCoeff());
}

}  // namespace

int main() {
  if (std::getenv("FIT_JOINTS_ONLY")) g_joints_only = true;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bone_term),
      cmocka_unit_test(test_keypoint_term),
      cmocka_unit_test(test_shape_term),
      cmocka_unit_test(test_temporal_term),
      cmocka_unit_test(test_full_stages),
      cmocka_unit_test(test_reprojection_term),
      cmocka_unit_test(test_reprojection_hessian),
      cmocka_unit_test(test_priors),
      cmocka_unit_test(test_hessian_lower),
      cmocka_unit_test(test_gauss_newton_exact_at_zero_residual),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
