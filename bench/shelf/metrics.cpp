#include "metrics.hpp"

#include <mvfit/camera.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace shelf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kLimbEnds[9][2] = {{0, 1}, {1, 2}, {3, 4}, {4, 5}, {6, 7}, {7, 8}, {9, 10}, {10, 11}, {12, 13}};

bool finite3(const double* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }
double dist(const double* a, const double* b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

}  // namespace

const char* limb_name(int limb) {
  static const char* const names[kNumLimbs] = {"r_lower_leg", "r_upper_leg", "l_upper_leg", "l_lower_leg",
                                               "r_lower_arm", "r_upper_arm", "l_upper_arm", "l_lower_arm",
                                               "head",        "torso"};
  return names[limb];
}

void ActorScore::add(const double* gt, const double* pred) {
  ++gt_frames;
  if (!pred) return;
  ++predicted;
  for (int j = 0; j < 15; ++j)
    if (finite3(gt + 3 * j) && finite3(pred + 3 * j)) {
      joint_sum[j] += dist(gt + 3 * j, pred + 3 * j);
      joint_n[j]++;
    }
  auto correct = [](const double* ps, const double* pe, const double* gs, const double* ge) {
    if (!finite3(ps) || !finite3(pe)) return false;
    return (dist(ps, gs) + dist(pe, ge)) / 2.0 <= 0.5 * dist(gs, ge);
  };
  for (int l = 0; l < 9; ++l) {
    const int s = kLimbEnds[l][0], e = kLimbEnds[l][1];
    limb_correct[l] += correct(pred + 3 * s, pred + 3 * e, gt + 3 * s, gt + 3 * e);
  }
  double ph[3], gh[3];
  for (int c = 0; c < 3; ++c) {
    ph[c] = 0.5 * (pred[6 + c] + pred[9 + c]);
    gh[c] = 0.5 * (gt[6 + c] + gt[9 + c]);
  }
  limb_correct[9] += correct(ph, pred + 36, gh, gt + 36);
}

double ActorScore::mean13_mm() const {
  double s = 0;
  long n = 0;
  for (int j : kMeanJoints) s += joint_sum[j], n += joint_n[j];
  return n ? 1000.0 * s / n : kNaN;
}

double ActorScore::joint_mm(int j) const { return joint_n[j] ? 1000.0 * joint_sum[j] / joint_n[j] : kNaN; }

double ActorScore::pcp() const {
  long c = 0;
  for (long x : limb_correct) c += x;
  return gt_frames ? static_cast<double>(c) / (kNumLimbs * gt_frames) : kNaN;
}

double ActorScore::limb_pcp(int limb) const {
  return gt_frames ? static_cast<double>(limb_correct[limb]) / gt_frames : kNaN;
}

double ActorScore::coverage13() const {
  long n = 0;
  for (int j : kMeanJoints) n += joint_n[j];
  return gt_frames ? static_cast<double>(n) / (13.0 * gt_frames) : kNaN;
}

ActorScore& ActorScore::operator+=(const ActorScore& o) {
  gt_frames += o.gt_frames;
  predicted += o.predicted;
  for (int l = 0; l < kNumLimbs; ++l) limb_correct[l] += o.limb_correct[l];
  for (int j = 0; j < 15; ++j) joint_sum[j] += o.joint_sum[j], joint_n[j] += o.joint_n[j];
  return *this;
}

void Mean3::add(const double* v) {
  if (!finite3(v)) return;
  for (int c = 0; c < 3; ++c) sum[c] += v[c];
  ++n;
}

double Mean3::get(int c) const { return n ? sum[c] / n : kNaN; }

std::array<double, 3> in_body_frame(const double aa[3], const double* a, const double* b) {
  double R[9];
  mvfit_rotation_to_matrix(R, aa);
  std::array<double, 3> out{};
  for (int r = 0; r < 3; ++r) {
    out[r] = 0;
    for (int c = 0; c < 3; ++c) out[r] += R[3 * c + r] * (a[c] - b[c]);  // R^T (a - b), R row-major
  }
  return out;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace shelf
