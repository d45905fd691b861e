// The 10 shape directions of the mannequin, one standard deviation each.
//
// Apart from stature (a uniform scale about the floor) every direction is a
// skeleton-driven displacement field: for each bone k it prescribes how the
// segment's two ends move (dA, dB) and a per-axis radial scale rho of the
// vertices' offset from the segment; a vertex moves by the skinning-weighted
// blend over bones of
//     (1 - t) dA_k + t dB_k + rho_k * (v - closest point on segment k),
// with t the vertex's position along the segment. The skinning weights make the
// field smooth across joints. Magnitudes are adult standard deviations from
// anthropometric surveys (ANSUR-like), see docs/model.md.
#include <cmath>

#include "core/model/mannequin_impl.hpp"

namespace mvfit::mannequin {
namespace {

struct Spec {
  std::array<Vec3, kNumJoints> dA, dB, rho;
  Spec() {
    dA.fill(Vec3::Zero());
    dB.fill(Vec3::Zero());
    rho.fill(Vec3::Zero());
  }
};

const int kLeftLeg[] = {1, 4, 7, 10}, kRightLeg[] = {2, 5, 8, 11};
const int kLeftArm[] = {16, 18, 20, 22}, kRightArm[] = {17, 19, 21, 23};
const int kTrunkBones[] = {0, 3, 6, 9, 12, 15, 13, 14};

double side(int k, const Skeleton& s) { return s.bone_b[k].x() >= 0 ? 1.0 : -1.0; }

Vec3 iso(double r) { return Vec3::Constant(r); }

// Girth: fatter/thinner everywhere, least at head, hands and feet (whose
// bones sit near the soles, so the floor contact stays put), plus some belly.
Spec girth() {
  Spec p;
  for (int k : {0, 3, 6, 9, 1, 2, 4, 5, 13, 14, 16, 17, 18, 19}) p.rho[k] = iso(0.07);
  p.rho[12] = iso(0.04);
  p.rho[15] = iso(0.015);
  for (int k : {20, 21}) p.rho[k] = iso(0.04);
  for (int k : {22, 23}) p.rho[k] = iso(0.025);
  for (int k : {7, 8}) p.rho[k] = iso(0.02);
  for (int k : {10, 11}) p.rho[k] = iso(0.01);
  return p;
}

// Longer legs and a shorter trunk at the same stature: leg points stretch
// about the floor, trunk points compress toward the head top, arms ride along.
Spec leg_length(const Skeleton& s) {
  const double d = 0.022, yh = s.joints[1].y(), H = kStature;
  auto leg = [&](const Vec3& q) { return Vec3(0, d * std::max(q.y(), 0.0) / yh, 0); };
  auto trunk = [&](const Vec3& q) {
    return Vec3(0, d * std::min(1.0, (H - q.y()) / (H - yh)), 0);
  };
  Spec p;
  for (int k : kTrunkBones) {
    p.dA[k] = trunk(s.bone_a[k]);
    p.dB[k] = trunk(s.bone_b[k]);
  }
  for (int k : kLeftLeg) p.dA[k] = leg(s.bone_a[k]), p.dB[k] = leg(s.bone_b[k]);
  for (int k : kRightLeg) p.dA[k] = leg(s.bone_a[k]), p.dB[k] = leg(s.bone_b[k]);
  for (int k : kLeftArm) p.dA[k] = p.dB[k] = trunk(s.joints[16]);
  for (int k : kRightArm) p.dA[k] = p.dB[k] = trunk(s.joints[17]);
  return p;
}

// Shoulder (biacromial) width: collars and arms move out, the upper chest widens.
Spec shoulder_width(const Skeleton& s) {
  const double d = 0.010;
  Spec p;
  for (int c : {13, 14}) {
    const double sx = side(c, s);
    p.dA[c] = Vec3(0.4 * d * sx, 0, 0);
    p.dB[c] = Vec3(d * sx, 0, 0);
  }
  for (int k : kLeftArm) p.dA[k] = p.dB[k] = Vec3(d, 0, 0);
  for (int k : kRightArm) p.dA[k] = p.dB[k] = Vec3(-d, 0, 0);
  p.rho[9] = Vec3(0.03, 0, 0);
  return p;
}

// Hip width: wider pelvis, hip joints out, legs follow with a taper.
Spec hip_width(const Skeleton& s) {
  const double d = 0.013;
  Spec p;
  p.rho[0] = Vec3(0.09, 0, 0);
  for (const int* chain : {kLeftLeg, kRightLeg}) {
    const double sx = side(chain[0], s);
    const double f[4][2] = {{1.0, 0.5}, {0.5, 0.3}, {0.3, 0.3}, {0.3, 0.3}};
    for (int c = 0; c < 4; ++c) {
      p.dA[chain[c]] = Vec3(f[c][0] * d * sx, 0, 0);
      p.dB[chain[c]] = Vec3(f[c][1] * d * sx, 0, 0);
    }
    p.rho[chain[0]] = Vec3(0.02, 0.0, 0.02);
  }
  return p;
}

// Arm length: upper arm, forearm and hand lengthen along the (sideways) arm.
Spec arm_length(const Skeleton& s) {
  const double up = 0.010, fore = 0.009, knuckle = 0.002, tip = 0.004;
  const double ends[5] = {0.0, up, up + fore, up + fore + knuckle, up + fore + tip};
  Spec p;
  for (const int* chain : {kLeftArm, kRightArm}) {
    const double sx = side(chain[0], s);
    for (int c = 0; c < 4; ++c) {
      p.dA[chain[c]] = Vec3(ends[c] * sx, 0, 0);
      p.dB[chain[c]] = Vec3(ends[c + 1] * sx, 0, 0);
    }
  }
  return p;
}

// Head size: the head scales about the head joint (skull base).
Spec head_size(const Skeleton& s) {
  const double c = 0.035;
  Spec p;
  p.dB[15] = c * (s.bone_b[15] - s.bone_a[15]);
  p.rho[15] = iso(c);
  p.rho[12] = iso(0.015);
  return p;
}

// Chest depth: the rib cage deepens front and back.
Spec chest_depth() {
  Spec p;
  p.rho[9] = Vec3(0, 0, 0.08);
  p.rho[6] = Vec3(0, 0, 0.06);
  p.rho[3] = Vec3(0, 0, 0.02);
  return p;
}

// Upper versus lower body mass: broad chest and arms vs broad hips and thighs.
Spec upper_lower() {
  Spec p;
  for (int k : {6, 9, 13, 14, 16, 17}) p.rho[k] = iso(0.05);
  for (int k : {18, 19}) p.rho[k] = iso(0.03);
  p.rho[0] = iso(-0.05);
  for (int k : {1, 2}) p.rho[k] = iso(-0.05);
  for (int k : {4, 5}) p.rho[k] = iso(-0.03);
  return p;
}

void apply(const Skeleton& s, const Mesh& m, const MatX& w, const Spec& p, MatX& dirs, int col) {
  for (size_t i = 0; i < m.v.size(); ++i) {
    Vec3 d = Vec3::Zero();
    for (int k = 0; k < kNumJoints; ++k) {
      const double wk = w(static_cast<Eigen::Index>(i), k);
      if (wk == 0.0) continue;
      const double t = segment_param(s.bone_a[k], s.bone_b[k], m.v[i]);
      // Radial offsets of the collar regions (upper lateral chest, top of the
      // shoulders) are taken from the spine, like the rest of the trunk, so
      // girth widens the chest instead of pushing its sides down.
      const int r = (k == 13 || k == 14) ? 9 : k;
      const double tr = segment_param(s.bone_a[r], s.bone_b[r], m.v[i]);
      const Vec3 c = s.bone_a[r] + tr * (s.bone_b[r] - s.bone_a[r]);
      d += wk * ((1 - t) * p.dA[k] + t * p.dB[k] + p.rho[k].cwiseProduct(m.v[i] - c));
    }
    for (int c = 0; c < 3; ++c) dirs(3 * static_cast<Eigen::Index>(i) + c, col) = d[c];
  }
}

// Belly protrusion: a smooth bump on the front of the abdomen, carried by the
// trunk bones' weights.
void belly(const Mesh& m, const MatX& w, double amp, MatX& dirs, int col) {
  for (size_t i = 0; i < m.v.size(); ++i) {
    const Vec3& v = m.v[i];
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    const double trunk = w(r, 0) + w(r, 3) + w(r, 6);
    const double fy = std::exp(-std::pow((v.y() - 1.00) / 0.11, 2));
    const double fx = std::exp(-std::pow(v.x() / 0.11, 2));
    const double t = std::clamp(v.z() / 0.07, 0.0, 1.0);
    const double fz = t * t * (3 - 2 * t);
    dirs(3 * r + 2, col) += amp * trunk * fx * fy * fz;
  }
}

}  // namespace

MatX shape_directions(const Skeleton& s, const Mesh& m, const MatX& w) {
  const Eigen::Index n = static_cast<Eigen::Index>(m.v.size());
  MatX dirs = MatX::Zero(3 * n, kNumShapeDirs);
  // 1: stature, 7.5 cm per sigma, a uniform scale about the floor point under
  // the body centre (measured stature, so +1 sigma is exactly +7.5 cm).
  double ymin = 1e30, ymax = -1e30;
  for (const Vec3& v : m.v) ymin = std::min(ymin, v.y()), ymax = std::max(ymax, v.y());
  const double c = 0.075 / (ymax - ymin);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 d = c * (m.v[i] - Vec3(0, ymin, 0));
    for (int k = 0; k < 3; ++k) dirs(3 * i + k, 0) = d[k];
  }
  apply(s, m, w, girth(), dirs, 1);
  belly(m, w, 0.008, dirs, 1);
  apply(s, m, w, leg_length(s), dirs, 2);
  apply(s, m, w, shoulder_width(s), dirs, 3);
  apply(s, m, w, hip_width(s), dirs, 4);
  apply(s, m, w, arm_length(s), dirs, 5);
  apply(s, m, w, head_size(s), dirs, 6);
  apply(s, m, w, chest_depth(), dirs, 7);
  belly(m, w, 0.010, dirs, 8);
  apply(s, m, w, upper_lower(), dirs, 9);
  return dirs;
}

}  // namespace mvfit::mannequin
