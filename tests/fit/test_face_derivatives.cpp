// The face stage's terms against central differences: the keypoints'
// Jacobian over the expression coefficients (ModelKeypoints with
// num_expression: parameters [shape, expression]) and the face stage's
// energy gradient (keypoints, the pose prior, the expression prior over the
// coefficients after the shape only), on a random model with expression
// directions. Also the forward mesh with an expression against Kinematics.
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/random_model.hpp"
#include "core/fit/pose_prior.hpp"
#include "core/fit/stage_energy.hpp"
#include "core/model/kinematics.hpp"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::fit;

namespace {

constexpr int kNb = 6, kNe = 4;

const Model& model() {
  static const Model m = [] {
    Model x = testing::make_random_model({240, kNb, 11, false, 0.02, 0.02, {}});
    testing::TestRng rng(5);
    x.exprdirs.resize(3 * x.num_vertices(), kNe);
    for (Eigen::Index i = 0; i < x.exprdirs.size(); ++i) x.exprdirs.data()[i] = rng.uniform(-0.01, 0.01);
    validate(x);
    finalize(x);
    return x;
  }();
  return m;
}

FitLayout layout() {
  FitLayout l = joints_layout(model());
  l.keypoints.push_back({"vert_a", {{-1, 17, 1.0}}, 1.0, 3});
  l.keypoints.push_back({"vert_b", {{-1, 120, 1.0}}, 1.0, 3});
  l.keypoints.push_back({"blend", {{15, -1, 0.4}, {-1, 101, 0.6}}, 1.0, 3});
  return l;
}

double max_rel_err(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

void test_keypoint_jacobian(void**) {
  ModelKeypoints kp(model(), layout(), kNb, false, kNe);
  assert_int_equal(kp.num_betas(), kNb + kNe);
  testing::TestRng rng(7);
  std::vector<double> c(kNb + kNe), pose(72);
  for (double& v : c) v = rng.uniform(-1, 1);
  for (double& v : pose) v = rng.uniform(-0.4, 0.4);
  const double trans[3] = {0.1, -0.2, 0.3};
  KeypointEval ev = kp.make_eval(), e2 = kp.make_eval();
  kp.evaluate(c.data(), pose.data(), trans, true, ev);
  const int k = kp.layout().size();
  const double h = 1e-6;
  // Central differences of the keypoints over one parameter vector (the
  // coefficients or the pose), the other held.
  auto central = [&](std::vector<double>& p, bool coefficients) {
    Eigen::MatrixXd fd(3 * k, static_cast<int>(p.size()));
    for (size_t j = 0; j < p.size(); ++j) {
      const double keep = p[j];
      MatX3 pts[2];
      for (int side = 0; side < 2; ++side) {
        p[j] = keep + (side ? -h : h);
        kp.evaluate(coefficients ? p.data() : c.data(), coefficients ? pose.data() : p.data(), trans, false, e2);
        pts[side] = e2.points;
      }
      p[j] = keep;
      const MatX3 d = (pts[0] - pts[1]) / (2 * h);
      for (int r = 0; r < k; ++r)
        for (int x = 0; x < 3; ++x) fd(3 * r + x, static_cast<int>(j)) = d(r, x);
    }
    return fd;
  };
  const Eigen::MatrixXd fd = central(c, true), fdp = central(pose, false);
  const double eb = max_rel_err(ev.d_betas, fd), ep = max_rel_err(ev.d_pose, fdp);
  std::printf("d keypoints / d (shape, expression): %.2e; d / d pose: %.2e\n", eb, ep);
  assert_true(eb < 1e-6);
  assert_true(ep < 1e-6);
  // The expression columns are not zero (the test sees them) and match forward().
  assert_true(ev.d_betas.rightCols(kNe).cwiseAbs().maxCoeff() > 1e-3);
  std::vector<double> verts(3 * model().num_vertices()), joints(72);
  forward(model(), c.data(), kNb, pose.data(), trans, verts.data(), joints.data(), c.data() + kNb, kNe);
  const double dv = (Eigen::Map<const Eigen::Vector3d>(verts.data() + 3 * 17) - ev.points.row(24).transpose()).norm();
  const double dj = (Eigen::Map<const Eigen::Vector3d>(joints.data() + 3 * 5) - ev.points.row(5).transpose()).norm();
  std::printf("forward vs kinematics with an expression: vertex %.2e m, joint %.2e m\n", dv, dj);
  assert_true(dv < 1e-12 && dj < 1e-12);
}

void test_face_stage_gradient(void**) {
  ModelKeypoints kp(model(), layout(), kNb, false, kNe);
  StageEnergy e(kp);
  testing::TestRng rng(9);
  const int k = kp.layout().size();
  MatX3 target(k, 3);
  std::vector<double> conf(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) {
    for (int c = 0; c < 3; ++c) target(i, c) = rng.uniform(-1, 1);
    conf[i] = rng.uniform(0.2, 1.0);
  }
  BuiltinPosePrior prior;
  StageSetup s;
  s.kind = StageKind::keypoints;
  const int n = 72 + kNb + kNe;
  s.vars = StageVars{n, 0, 72, -1, kNb + kNe};
  s.weights = StageWeights{5.0, 0.0, 3.0, 1.0};
  s.shape_prior_first = kNb;
  s.target = &target;
  s.conf = &conf;
  s.prior = &prior;
  static const double ft[3] = {0.1, 0.2, -0.3};
  s.fixed_trans = ft;
  e.setup(s);
  std::vector<double> x(static_cast<size_t>(n)), g(static_cast<size_t>(n));
  for (double& v : x) v = rng.uniform(-0.4, 0.4);
  e.gradient(x.data(), g.data());
  Eigen::VectorXd fd(n);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
    std::vector<double> a = x, b = x;
    a[i] += h, b[i] -= h;
    fd[i] = (e.value(a.data()) - e.value(b.data())) / (2 * h);
  }
  const double err = max_rel_err(Eigen::Map<Eigen::VectorXd>(g.data(), n), fd);
  // The expression prior covers the expression only: 3 * |psi|^2.
  double psi2 = 0;
  for (int i = 0; i < kNe; ++i) psi2 += x[72 + kNb + i] * x[72 + kNb + i];
  const double shape_term = e.terms(x.data()).shape;
  std::printf("face stage gradient vs central differences: %.2e; expression prior %.6f (3 |psi|^2 = %.6f)\n", err,
              shape_term, 3.0 * psi2);
  assert_true(err < 1e-6);
  assert_true(std::abs(shape_term - 3.0 * psi2) < 1e-12);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_keypoint_jacobian),
      cmocka_unit_test(test_face_stage_gradient),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
