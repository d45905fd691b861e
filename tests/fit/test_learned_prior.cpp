// The compiled-in learned pose prior and joint limits against the files the
// mocap tool writes (tools/mocap/build.py): the embedded arrays equal
// data/mocap/cmu_prior.npz exactly, the prior is the fitter's default, and the
// generated limits hold the retargeted training poses that the legacy table
// did not.
#include <cmath>
#include <cstdio>
#include <string>

#include "core/fit/fitter.hpp"
#include "core/fit/joint_limits.hpp"
#include "core/fit/learned_prior_data.hpp"
#include "core/fit/pose_prior.hpp"
#include "io/npz/default_model.hpp"
#include "io/npz/npz.hpp"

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

const std::string kData = std::string(MVFIT_SOURCE_DIR) + "/data/mocap/";

void test_embedded_equals_npz(void**) {
  const auto a = io::read_npz(kData + "cmu_prior.npz");
  const io::NpyArray &m = a.at("means"), &c = a.at("covars"), &w = a.at("weights");
  const int k = learned::kComponents;
  assert_int_equal(w.data.size(), k);
  assert_int_equal(m.data.size(), k * 69);
  assert_int_equal(c.data.size(), k * 69 * 69);
  for (int i = 0; i < k; ++i) assert_true(w.data[i] == learned::kWeights[i]);
  for (size_t i = 0; i < m.data.size(); ++i) assert_true(m.data[i] == learned::kMeans[i]);
  for (size_t i = 0; i < c.data.size(); ++i) assert_true(c.data[i] == learned::kCovars[i]);
  // The same energy as a GmmPosePrior loaded from the file (what the C API does).
  const GmmPosePrior from_file(m.data, c.data, w.data, k);
  const PosePrior& embedded = *learned_pose_prior();
  double x[69];
  for (int i = 0; i < 69; ++i) x[i] = m.data[i] + 0.01 * std::sin(i);
  assert_true(std::abs(from_file.evaluate(x, nullptr, nullptr) - embedded.evaluate(x, nullptr, nullptr)) < 1e-12);
}

void test_default_of_fitter(void**) {
  Fitter f(io::default_model());
  assert_ptr_equal(&f.pose_prior(), learned_pose_prior().get());
  f.set_pose_prior(std::make_shared<BuiltinPosePrior>());
  assert_string_equal(f.pose_prior().name().c_str(), "builtin");
  f.set_pose_prior(nullptr);  // back to the default
  assert_ptr_equal(&f.pose_prior(), learned_pose_prior().get());
}

// Held-out poses (subject 03, 02_05: never trained on) are far likelier under
// the learned prior than under the hand-tuned one, both as normalized negative
// log-likelihoods in nats (the built-in omits its constant: added here).
void test_heldout_likelihood(void**) {
  const auto a = io::read_npz(kData + "heldout.npz");
  const io::NpyArray& pose = a.at("pose");
  const size_t n = static_cast<size_t>(pose.shape[0]);
  const BuiltinPosePrior hand;
  double hand_const = 0.5 * 69 * std::log(2 * M_PI);
  for (int i = 0; i < 69; ++i) hand_const += std::log(hand.sigma()[i]);
  const PosePrior& learned = *learned_pose_prior();
  double nll_l = 0, nll_h = 0;
  for (size_t f = 0; f < n; ++f) {
    const double* x = &pose.data[f * 72 + 3];
    nll_l += learned.evaluate(x, nullptr, nullptr) / n;
    nll_h += (hand.evaluate(x, nullptr, nullptr) + hand_const) / n;
  }
  std::printf("held-out NLL per frame: learned %.1f, hand-tuned %.1f nats\n", nll_l, nll_h);
  assert_true(nll_l < nll_h - 50.0);
}

int count_outside(const JointLimits& l, const io::NpyArray& pose) {
  int out = 0;
  for (int64_t f = 0; f < pose.shape[0]; ++f) out += !within_limits(l, &pose.data[static_cast<size_t>(f) * 72]);
  return out;
}

void test_limits_hold_training_data(void**) {
  const auto a = io::read_npz(kData + "train.npz");
  const io::NpyArray& pose = a.at("pose");
  const int n = static_cast<int>(pose.shape[0]);
  const int now = count_outside(default_joint_limits(), pose), before = count_outside(legacy_joint_limits(), pose);
  std::printf("training frames outside the limits: %d of %d (legacy table: %d)\n", now, n, before);
  // The glitch frames (a flipped foot in 298 frames of 01_12, tools/mocap/README.md)
  // and the values beyond the 0.1 / 99.9 % quantiles are outside by design: 430
  // frames (5.2 %) when written; at most 6 %.
  assert_true(now <= 0.06 * n);
  assert_true(before > 0.5 * n);  // the hand-written table did not hold real motion
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_embedded_equals_npz),
      cmocka_unit_test(test_default_of_fitter),
      cmocka_unit_test(test_heldout_likelihood),
      cmocka_unit_test(test_limits_hold_training_data),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
