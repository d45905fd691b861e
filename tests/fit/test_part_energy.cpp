// The part stages' reduced objective (part_energy.hpp) and its descent
// (part_stage.hpp): on random models, the reduced residuals' Jacobian against
// central differences, its value, gradient and Hessian against the whole-vector
// StageEnergy restricted to the free values, the arrowhead structure (no
// Hessian entry between two blocks; the two "hands" apart), and the optimum
// against lm_presolve over the whole vector with the held values pinned; with
// no free coefficient the keypoints are PartEnergy's held evaluation (the free
// joints' subtrees only), without, the whole chain's.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <cstdio>
#include <vector>

#include "common/random_model.hpp"
#include "core/common/error.hpp"
#include "core/fit/lm_presolve.hpp"
#include "core/fit/part_energy.hpp"
#include "core/fit/part_stage.hpp"
#include "core/fit/pose_prior.hpp"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::fit;

namespace {

constexpr int kNb = 6;

// A random SMPL-tree model: clean (one-hot skinning, no pose blend shapes, the
// structure of make_hands.py's hands) or generic (blended weights, blend shapes).
const Model& model(bool clean) {
  static const Model a = testing::make_random_model({240, kNb, 21, true, 0.0, 0.02, {}});
  static const Model b = testing::make_random_model({240, kNb, 22, false, 0.02, 0.02, {}});
  return clean ? a : b;
}

// Joint keypoints plus vertices homed on the "hands" (joints 22, 23) and a blend with an offset.
FitLayout layout(const Model& m) {
  FitLayout l = joints_layout(m);
  int found = 0;
  for (int v = 0; v < m.num_vertices() && found < 4; ++v)
    for (int j : {22, 23})
      if (m.weights(v, j) > 0.5 && found < 4) {
        l.keypoints.push_back({"tip" + std::to_string(found++), {{-1, v, 1.0}}, 1.0, 1});
        break;
      }
  assert_int_equal(found, 4);
  KeypointSource off{20, -1, 1.0};
  off.offset[0] = 0.02;
  off.offset[1] = -0.01;
  l.keypoints.push_back({"wrist_off", {off}, 1.0, 1});
  l.keypoints.push_back({"blend", {{18, -1, 0.4}, {-1, 7, 0.6}}, 1.0, 0});
  return l;
}

struct Case {
  const Model& m;
  FitLayout l;
  ModelKeypoints kp;
  StageEnergy full;
  PartEnergy part;
  MatX3 target;
  std::vector<double> conf, x, prev;
  std::vector<int> free;
  StageSetup s;
  double trans[3] = {0.05, -0.1, 0.2};
  std::shared_ptr<const PosePrior> prior;

  // free_joints' pose values free, the coefficients from first_coef on too (when >= 0).
  Case(bool clean, std::vector<int> free_joints, int first_coef, std::shared_ptr<const PosePrior> p)
      : m(model(clean)), l(layout(m)), kp(m, l, kNb), full(kp), part(kp, full), prior(std::move(p)) {
    testing::TestRng rng(clean ? 3 : 4);
    const int k = l.size(), np = m.num_pose_params(), n = np + kNb;
    x.resize(static_cast<size_t>(n));
    prev.resize(static_cast<size_t>(np));
    for (double& v : x) v = rng.uniform(-0.4, 0.4);
    for (double& v : prev) v = rng.uniform(-0.4, 0.4);
    for (int j : free_joints)
      for (int c = 0; c < 3; ++c) free.push_back(3 * j + c);
    std::sort(free.begin(), free.end());
    for (int b = first_coef; first_coef >= 0 && b < kNb; ++b) free.push_back(np + b);
    // Targets: the keypoints with the free values moved plus ~5 mm of noise (a
    // reachable optimum, as a part stage's), a few absent.
    std::vector<double> truth = x;
    for (int f : free) truth[f] += rng.uniform(-0.15, 0.15);
    KeypointEval ev = kp.make_eval();
    kp.evaluate(truth.data() + np, truth.data(), trans, false, ev);
    target.resize(k, 3);
    conf.resize(static_cast<size_t>(k));
    for (int i = 0; i < k; ++i) {
      for (int c = 0; c < 3; ++c) target(i, c) = ev.points(i, c) + rng.uniform(-0.005, 0.005);
      conf[i] = i % 7 == 3 ? 0.0 : rng.uniform(0.2, 1.0);
    }
    s.kind = StageKind::keypoints;
    s.vars = StageVars{n, 0, np, -1, kNb};
    s.weights = StageWeights{5.0, 0.0, 3.0, 1.0, 0.0};
    s.shape_prior_first = 2;
    s.target = &target;
    s.conf = &conf;
    s.prior = prior.get();
    s.fixed_trans = trans;
    s.prev_pose = prev.data();
    s.temporal_pose = 0.7;
    s.gn_damping = 0.3;
    part.setup(s, x, free);
  }
  std::vector<double> reduced() const {
    std::vector<double> r;
    for (int f : free) r.push_back(x[f]);
    return r;
  }
};

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// Jacobian vs central differences, value / gradient / Hessian vs the whole vector's.
// With a Cauchy loss the residuals are reweighted (their Jacobian drops the
// weight's derivative by design, terms.hpp): the gradient is then checked
// against central differences of the value instead.
void check_against_full(Case& c, const char* what) {
  const bool irls = c.s.keypoint_sigma_mm > 0.0;
  const int n = c.part.n(), nfull = c.s.vars.n;
  std::vector<double> xr = c.reduced();
  const Residuals& r0 = c.part.residuals(xr.data());
  const int rows = r0.rows;
  const Eigen::MatrixXd jac = r0.jac.topLeftCorner(rows, n);
  Eigen::MatrixXd fd(rows, n);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6, keep = xr[i];
    xr[i] = keep + h;
    const Eigen::VectorXd a = c.part.residuals(xr.data()).r.head(rows);
    xr[i] = keep - h;
    const Eigen::VectorXd b = c.part.residuals(xr.data()).r.head(rows);
    xr[i] = keep;
    fd.col(i) = (a - b) / (2 * h);
  }
  double ej = rel(jac, fd);
  if (irls) {
    std::vector<double> gv(static_cast<size_t>(n)), hv(static_cast<size_t>(n) * n);
    c.part.linearize(xr.data(), gv.data(), hv.data());
    Eigen::VectorXd ga(n), gd(n);
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6, keep = xr[i];
      xr[i] = keep + h;
      const double fa = c.part.value(xr.data());
      xr[i] = keep - h;
      const double fb = c.part.value(xr.data());
      xr[i] = keep;
      ga[i] = gv[i];
      gd[i] = (fa - fb) / (2 * h);
    }
    ej = rel(ga, gd);  // relative to the gradient's scale (~1e3 here): rounding of f ~1e3 over h gives ~1e-9
  }
  std::vector<double> g(static_cast<size_t>(n)), h(static_cast<size_t>(n) * n);
  c.part.linearize(xr.data(), g.data(), h.data());
  std::vector<double> xf, gf(static_cast<size_t>(nfull)), hf(static_cast<size_t>(nfull) * nfull);
  c.part.expand(xr.data(), xf);
  const double f_full = c.full.value(xf.data()), f_part = c.part.value(xr.data());
  c.full.gradient(xf.data(), gf.data());
  c.full.hessian_lower(xf.data(), hf.data());
  Eigen::VectorXd gr(n), gfr(n);
  Eigen::MatrixXd hr = Eigen::MatrixXd::Zero(n, n), hfr = hr;
  std::vector<int> block_of(static_cast<size_t>(n), -1);  // -1: the border
  for (size_t b = 0; b < c.part.blocks().size(); ++b)
    for (int i : c.part.blocks()[b]) block_of[i] = static_cast<int>(b);
  double outside = 0.0;  // the whole Hessian's largest entry between two blocks
  for (int i = 0; i < n; ++i) {
    gr[i] = g[i];
    gfr[i] = gf[c.free[i]];
    for (int j = 0; j <= i; ++j) {
      hr(i, j) = h[static_cast<size_t>(i) * n + j];
      hfr(i, j) = hf[static_cast<size_t>(c.free[i]) * nfull + c.free[j]];
      if (block_of[i] >= 0 && block_of[j] >= 0 && block_of[i] != block_of[j]) outside = std::max(outside, std::abs(hfr(i, j)));
    }
  }
  const double eg = rel(gr, gfr), eh = rel(hr, hfr);
  std::printf("%s: %d free, %zu blocks, border %zu; %s vs central differences %.2e; value %.3e vs %.3e; "
              "gradient %.2e, hessian %.2e vs the whole vector's; largest entry between blocks %.1e\n",
              what, n, c.part.blocks().size(), c.part.border().size(), irls ? "gradient" : "jacobian", ej, f_part,
              f_full, eg, eh, outside);
  // Central differences of smooth residuals at h = 1e-6 agree to ~1e-9; 1e-6 is the brief's bound.
  assert_true(ej < 1e-6);
  // The same terms over the same point: equal to rounding.
  assert_true(std::abs(f_part - f_full) <= 1e-12 * std::max(1.0, std::abs(f_full)));
  assert_true(eg < 1e-10);
  assert_true(eh < 1e-10);
  assert_true(outside == 0.0);
}

// The optimum of the reduced descent against lm_presolve over the whole vector, pinned.
void check_optimum(Case& c, const char* what) {
  const int n = c.part.n(), nfull = c.s.vars.n;
  std::vector<double> lo(static_cast<size_t>(nfull)), hi(static_cast<size_t>(nfull));
  for (int i = 0; i < nfull; ++i) lo[i] = hi[i] = c.x[i];
  std::vector<double> rlo, rhi;
  for (int f : c.free) {
    lo[f] = f < c.s.vars.betas ? -1.5 : -3.0;
    hi[f] = -lo[f];
    rlo.push_back(lo[f]);
    rhi.push_back(hi[f]);
  }
  // Without the curvature damping (it only shapes steps, check_against_full
  // covers it) the Gauss-Newton steps converge in tens of steps, not hundreds.
  c.s.gn_damping = 0.0;
  c.part.setup(c.s, c.x, c.free);
  const PresolveResult a = part_descent(c.part, c.reduced(), rlo, rhi, 500, 1e-13);
  c.full.setup(c.s);
  const PresolveResult b = lm_presolve(c.full, c.x, lo, hi, 500, 1e-13);
  double dx = 0.0;
  for (int i = 0; i < n; ++i) dx = std::max(dx, std::abs(a.x[i] - b.x[c.free[i]]));
  std::printf("%s optimum: f %.9e (%d steps) vs the whole vector's %.9e (%d steps), largest difference %.2e\n", what,
              a.f, a.iterations, b.f, b.iterations, dx);
  // At a minimum: the gradient over the values off their bounds vanishes.
  std::vector<double> g(static_cast<size_t>(n)), h(static_cast<size_t>(n) * n);
  c.part.linearize(a.x.data(), g.data(), h.data());
  double gmax = 0.0;
  for (int i = 0; i < n; ++i)
    if (a.x[i] > rlo[i] + 1e-9 && a.x[i] < rhi[i] - 1e-9) gmax = std::max(gmax, std::abs(g[i]));
  std::printf("%s: largest gradient off the bounds at the optimum %.2e (objective %.3e at the start)\n", what, gmax,
              a.f0);
  assert_true(a.f < a.f0);
  assert_true(gmax < 1e-6 * a.f0);
  assert_true(std::abs(a.f - b.f) <= 1e-9 * std::max(1.0, std::abs(b.f)));
  // Both reach the same minimum (their steps are the same to rounding): 1e-6 rad in the values.
  assert_true(dx < 1e-6);
}

void test_hands_structure(void**) {
  // Wrists (20, 21) and the "hands" (22, 23) free, a diagonal prior: each hand's
  // joint (22 or 23) is a block, the wrists the border only if branching (not here).
  Case c(true, {20, 21, 22, 23}, -1, std::make_shared<BuiltinPosePrior>());
  check_against_full(c, "hands, one-hot skinning");
  assert_true(c.part.blocks().size() >= 2);  // left and right apart
  check_optimum(c, "hands, one-hot skinning");
}

void test_generic_model(void**) {
  // Blended skinning and pose blend shapes, the learned (mixture) prior, free
  // shape coefficients past shape_prior_first and before it.
  Case c(false, {13, 16, 18, 20, 21}, 1, learned_pose_prior());
  check_against_full(c, "generic model, mixture prior, coefficients");
  check_optimum(c, "generic model, mixture prior, coefficients");
}

void test_generic_model_held(void**) {
  // The same without free coefficients: the keypoints come from the held
  // evaluation (ModelKeypoints::hold), blend shapes and the mixture prior included.
  Case c(false, {13, 16, 18, 20, 21}, -1, learned_pose_prior());
  check_against_full(c, "generic model, mixture prior, held");
  check_optimum(c, "generic model, mixture prior, held");
  // The keypoints' Cauchy loss at 8 mm (the errors reach centimetres: its scale matters).
  c.s.keypoint_sigma_mm = 8.0;
  c.part.setup(c.s, c.x, c.free);
  check_against_full(c, "generic model, mixture prior, held, Cauchy");
}

void test_branching_border(void**) {
  // Spine3 (9) with three free children (12, 13, 14): spine3 is the border and
  // the children's chains are blocks.
  Case c(true, {9, 12, 13, 14, 15, 16, 17}, -1, std::make_shared<BuiltinPosePrior>());
  assert_int_equal(static_cast<int>(c.part.border().size()), 3);
  check_against_full(c, "branching at spine3");
  check_optimum(c, "branching at spine3");
}

void test_bad_setup(void**) {
  Case c(true, {20}, -1, nullptr);
  StageSetup s = c.s;
  s.vars.trans = 0;  // a free translation is not a part stage
  bool threw = false;
  try {
    c.part.setup(s, c.x, c.free);
  } catch (const Error& e) {
    threw = e.code() == Errc::inval;
  }
  assert_true(threw);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hands_structure),
      cmocka_unit_test(test_generic_model),
      cmocka_unit_test(test_generic_model_held),
      cmocka_unit_test(test_branching_border),
      cmocka_unit_test(test_bad_setup),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
