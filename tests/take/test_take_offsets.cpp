// Keypoint offsets learned by the take refinement (TakeOptions::learn_offsets):
// the free-offset Jacobians of fit::ModelKeypoints against finite
// differences, the take's gradient with offset variables, and a take whose
// detector puts the hips and shoulders elsewhere than the layout says: the
// refinement must recover the planted offsets and fit the joints better than
// with the layout's offsets.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "common/random_model.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/model_keypoints.hpp"
#include "core/fit/pose_prior.hpp"
#include "core/layout/layout.hpp"
#include "core/take/take.hpp"
#include "io/npz/default_model.hpp"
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

const Model& model() { return io::default_model(); }

fit::FitLayout body25() { return fit::from_layout(builtin_layout("BODY_25"), model()); }

// A walking-like motion: thighs swing and spread, knees bend, arms swing and
// lift, the body turns slowly; within the joint limits.
std::vector<double> motion_pose(int f) {
  std::vector<double> p(72, 0.0);
  const double s = std::sin(2 * M_PI * f / 30.0), c = std::cos(2 * M_PI * f / 30.0);
  p[1] = 0.4 + 0.01 * f;
  p[3 * 1 + 0] = -0.6 * s;  // hips: flexion and abduction
  p[3 * 2 + 0] = 0.6 * s;
  p[3 * 1 + 2] = 0.2 + 0.15 * c;
  p[3 * 2 + 2] = -0.2 - 0.15 * c;
  p[3 * 4 + 0] = 0.5 + 0.5 * s;  // knees
  p[3 * 5 + 0] = 0.5 - 0.5 * s;
  p[3 * 16 + 2] = -0.9 + 0.4 * s;  // shoulders: lift and swing
  p[3 * 17 + 2] = 0.9 + 0.4 * c;
  p[3 * 16 + 1] = 0.5 * c;
  p[3 * 17 + 1] = -0.5 * s;
  p[3 * 18 + 1] = -0.6 - 0.3 * s;  // elbows
  p[3 * 19 + 1] = 0.6 + 0.3 * c;
  const fit::JointLimits& lim = fit::default_joint_limits();
  for (int i = 3; i < 72; ++i) p[static_cast<size_t>(i)] = std::clamp(p[static_cast<size_t>(i)], lim.lower[i] + 0.02, lim.upper[i] - 0.02);
  return p;
}

// Jacobians of the points with respect to the offset values and to the pose
// (the learned change turns with its frame) against central differences, on
// BODY_25 (hips with MidHip, shoulders with the neck: two mirrored groups) and
// BODY_25B (its upper neck adds a mid-line group, "central").
void check_jacobians(const char* name, int num_offsets, int num_central) {
  const fit::FitLayout layout = fit::from_layout(builtin_layout(name), model());
  fit::ModelKeypoints fixed(model(), layout, 4), free(model(), layout, 4, true);
  assert_int_equal(free.num_offset_params(), num_offsets);
  assert_int_equal(free.num_betas(), 4 + num_offsets);
  int central = 0;
  for (const fit::OffsetGroup& g : free.offset_groups()) central += g.central;
  assert_int_equal(central, num_central);
  const int nb = 4 + num_offsets;
  std::vector<double> pose = motion_pose(7), b(static_cast<size_t>(nb), 0.0);
  const double trans[3] = {0.1, 0.9, 2.0};
  for (int i = 0; i < 4; ++i) b[static_cast<size_t>(i)] = 0.2 * (i + 1) - 0.5;
  fit::KeypointEval a = fixed.make_eval(), e = free.make_eval(), ep = free.make_eval(), em = free.make_eval();
  fixed.evaluate(b.data(), pose.data(), trans, false, a);
  free.evaluate(b.data(), pose.data(), trans, true, e);
  assert_true((a.points - e.points).cwiseAbs().maxCoeff() == 0.0);  // zero changes: the layout's points
  for (int i = 4; i < nb; ++i) b[static_cast<size_t>(i)] = 0.01 * std::sin(1.3 * i);
  free.evaluate(b.data(), pose.data(), trans, true, e);
  double worst = 0, scale = 0;
  auto check_column = [&](const Eigen::MatrixXd& analytic, int col, std::vector<double>& v, size_t idx) {
    const double h = 1e-6, keep = v[idx];
    v[idx] = keep + h;
    free.evaluate(b.data(), pose.data(), trans, false, ep);
    v[idx] = keep - h;
    free.evaluate(b.data(), pose.data(), trans, false, em);
    v[idx] = keep;
    for (int k = 0; k < layout.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        const double fd = (ep.points(k, c) - em.points(k, c)) / (2 * h);
        worst = std::max(worst, std::abs(fd - analytic(3 * k + c, col)));
        scale = std::max(scale, std::abs(fd));
      }
  };
  for (int i = 0; i < nb; ++i) check_column(e.d_betas, i, b, static_cast<size_t>(i));
  for (int i = 0; i < 72; ++i) check_column(e.d_pose, i, pose, static_cast<size_t>(i));
  std::printf("%s free offsets: max |analytic - FD| = %.3g (scale %.3g)\n", name, worst, scale);
  assert_true(worst < 1e-6 * std::max(1.0, scale));
}

void test_jacobians(void**) {
  check_jacobians("BODY_25", 6, 0);
  check_jacobians("BODY_25B", 9, 1);
}

// The take problem's gradient with offset variables against differences of
// its value (shape and offsets free).
void test_gradient(void**) {
  const fit::FitLayout layout = body25();
  fit::ModelKeypoints kp(model(), layout, 4);
  fit::BuiltinPosePrior base;
  const fit::PosePrior& prior = base;
  std::vector<TakeFrame> frames;
  for (int f = 0; f < 5; ++f) {
    TakeFrame t;
    t.has_data = true;
    t.pose = motion_pose(3 * f);
    t.trans[1] = 0.9;
    std::vector<double> betas(4, 0.1);
    fit::KeypointEval ev = kp.make_eval();
    kp.evaluate(betas.data(), t.pose.data(), t.trans, false, ev);
    t.target = ev.points;
    for (int k = 0; k < layout.size(); ++k) t.target(k, 1) += 0.01 * std::sin(k + f);
    t.conf.assign(static_cast<size_t>(layout.size()), 1.0);
    frames.push_back(t);
  }
  TakeOptions o;
  o.learn_offsets = true;
  o.keypoint_sigma_mm = 30;
  o.threads = 2;
  TakeProblem p(model(), layout, prior, o, 4);
  assert_int_equal(p.num_shared(), 10);
  std::vector<double> shared(10, 0.0);
  for (int i = 4; i < 10; ++i) shared[static_cast<size_t>(i)] = 0.005 * std::cos(i);
  p.setup(frames, 1, 4, true, shared);
  double scale = 1;
  const double worst = take_test::gradient_error(p, &scale);
  std::printf("take gradient with offsets (n = %d): max |analytic - FD| = %.3g (scale %.3g)\n", p.n(), worst, scale);
  assert_true(worst < 1e-6 * scale);
}

// The detector puts the hips 3 cm higher and 1 cm further back than the
// layout says, and the shoulders 1.5 cm higher; exact 3D keypoints of 90
// frames of a moving body, per-frame estimates off the truth. Learned, the
// offsets come back to within millimetres and the joints are fitted closer.
void test_recovers_planted_offsets(void**) {
  const fit::FitLayout layout = body25();
  fit::FitLayout planted = layout;
  const Eigen::Vector3d hip_change(0.0, 0.03, -0.01), shoulder_change(0.0, 0.015, 0.0);
  for (fit::FitKeypoint& k : planted.keypoints)
    for (fit::KeypointSource& s : k.sources) {
      if (s.joint == 1 || s.joint == 2)
        for (int c = 0; c < 3; ++c) s.offset[static_cast<size_t>(c)] += hip_change[c];
      if (s.joint == 16 || s.joint == 17)
        for (int c = 0; c < 3; ++c) s.offset[static_cast<size_t>(c)] += shoulder_change[c];
    }
  fit::ModelKeypoints truth_kp(model(), planted, 10), joints(model(), fit::joints_layout(model()), 10);
  const std::vector<double> betas = {0.6, -0.4, 0.3, 0.2, -0.1, 0, 0, 0, 0, 0};
  auto shared_model = std::shared_ptr<const Model>(&model(), [](const Model*) {});
  testing::TestRng rng(5);
  const int n = 90;
  std::vector<fit::FitResult> fits;
  std::vector<Eigen::MatrixXd> truth_joints;
  for (int f = 0; f < n; ++f) {
    const std::vector<double> pose = motion_pose(f);
    const double trans[3] = {0.3 * std::sin(0.05 * f), 0.95, 0.01 * f};
    fit::KeypointEval ev = truth_kp.make_eval(), ej = joints.make_eval();
    truth_kp.evaluate(betas.data(), pose.data(), trans, false, ev);
    joints.evaluate(betas.data(), pose.data(), trans, false, ej);
    truth_joints.push_back(ej.points);
    fit::FitResult r;
    r.target = ev.points;
    r.target_conf.assign(static_cast<size_t>(layout.size()), 1.0);
    r.betas = betas;
    for (double& v : r.betas) v += rng.uniform(-0.2, 0.2);
    r.pose = pose;
    for (size_t i = 3; i < r.pose.size(); ++i) r.pose[i] += rng.uniform(-0.05, 0.05);
    for (int c = 0; c < 3; ++c) r.trans[c] = trans[c] + rng.uniform(-0.01, 0.01);
    fits.push_back(r);
  }
  auto run = [&](bool learn, MatX3& offsets) {
    TakeOptions o;
    o.learn_offsets = learn;
    o.reprojection = 0.0;
    o.threads = 2;
    Take take(shared_model, layout, std::make_shared<fit::BuiltinPosePrior>(), {}, o, 10);
    for (const fit::FitResult& r : fits) take.add_frame(&r, nullptr, true);
    take.refine(0, take.num_frames());
    offsets = take.keypoint_offsets();
    double err = 0;
    for (int f = 0; f < n; ++f) {
      const fit::FitResult r = take.result(static_cast<size_t>(f));
      fit::KeypointEval ej = joints.make_eval();
      joints.evaluate(r.betas.data(), r.pose.data(), r.trans, false, ej);
      err += (ej.points - truth_joints[static_cast<size_t>(f)]).rowwise().norm().mean() / n;
    }
    return err;
  };
  MatX3 held, learned;
  const double e0 = run(false, held), e1 = run(true, learned);
  const int lhip = 12, rhip = 9, lsho = 5;  // BODY_25
  const Eigen::Vector3d want_l = held.row(lhip).transpose() + hip_change;
  const Eigen::Vector3d want_s = held.row(lsho).transpose() + shoulder_change;
  const double hip_err = (learned.row(lhip).transpose() - want_l).norm();
  const double hip_err_r = (learned.row(rhip).transpose() - (held.row(rhip).transpose() + hip_change)).norm();
  const double sho_err = (learned.row(lsho).transpose() - want_s).norm();
  std::printf("planted offsets: hips recovered to %.1f / %.1f mm, shoulders to %.1f mm; "
              "24 joints %.2f mm with the layout's offsets, %.2f mm learned\n",
              1e3 * hip_err, 1e3 * hip_err_r, 1e3 * sho_err, 1e3 * e0, 1e3 * e1);
  assert_true(std::isnan(learned(0, 0)));  // the nose: a landmark, no offset
  // Measured 5.6 / 5.6 / 3.7 mm and 9.61 -> 2.69 mm: the minimum is not the
  // truth itself, as the shape and pose priors pull on the body (more
  // iterations move it further: 7.2 mm), so the bounds leave ~50 % margin.
  assert_true(hip_err < 0.008);
  assert_true(hip_err_r < 0.008);
  assert_true(sho_err < 0.006);
  assert_true(std::abs(learned(lhip, 0) + learned(rhip, 0)) < 1e-12);  // mirrored: one group
  assert_true(e1 < 0.4 * e0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jacobians),
      cmocka_unit_test(test_gradient),
      cmocka_unit_test(test_recovers_planted_offsets),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
