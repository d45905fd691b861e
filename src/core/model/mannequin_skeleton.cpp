// The designed body: SMPL-like joint positions and the SDF primitives around
// them, in design coordinates (floor at y = 0, stature kStature).
//
// Numbers are adult anthropometry for a 1.72 m person (hip width ~0.35 m,
// biacromial ~0.38 m, foot 0.25 m, arm span ~ stature), and the joints sit where
// SMPL's regressor puts them: hip joints inside the pelvis ~7 cm off the
// midline, knees and ankles at the joint centres, shoulders at the humeral head,
// the head joint at the skull base, hand joints at the knuckles.
#include <algorithm>
#include <cmath>

#include "core/model/mannequin_impl.hpp"

namespace mvfit::mannequin {
namespace {

Vec3 mirror(const Vec3& p) { return Vec3(-p.x(), p.y(), p.z()); }

Group mirror_group(Group g) {
  switch (g) {
    case kLegL: return kLegR;
    case kArmL: return kArmR;
    default: return g;
  }
}

struct Builder {
  Skeleton& s;
  // Adds a primitive on the left side (x > 0) and its mirror image.
  void both(Primitive p) {
    s.prims.push_back(p);
    p.a = mirror(p.a);
    p.b = mirror(p.b);
    p.group = mirror_group(p.group);
    s.prims.push_back(p);
  }
  void mid(const Primitive& p) { s.prims.push_back(p); }
};

Primitive cone(Vec3 a, double ra, Vec3 b, double rb, double blend, Group g,
               Vec3 scale = Vec3(1, 1, 1)) {
  Primitive p{};
  p.kind = PrimKind::round_cone;
  p.a = a;
  p.b = b;
  p.ra = ra;
  p.rb = rb;
  p.radii = Vec3::Zero();
  p.scale = scale;
  p.blend = blend;
  p.group = g;
  return p;
}

Primitive ellipsoid(Vec3 c, Vec3 radii, double blend, Group g) {
  Primitive p{};
  p.kind = PrimKind::ellipsoid;
  p.a = c;
  p.b = c;
  p.ra = p.rb = 0.0;
  p.radii = radii;
  p.scale = Vec3(1, 1, 1);
  p.blend = blend;
  p.group = g;
  return p;
}

// Conservative axis-aligned bounds of each primitive, grown by its blend radius,
// so the SDF can skip primitives that cannot affect a sample.
void finish_primitives(Skeleton& s) {
  for (Primitive& p : s.prims) {
    Vec3 lo, hi;
    if (p.kind == PrimKind::ellipsoid) {
      lo = p.a - p.radii;
      hi = p.a + p.radii;
    } else {
      // Scaled about a: a point q of the unscaled cone maps to a + scale*(q - a).
      const double r = std::max(p.ra, p.rb);
      const Vec3 rr = p.scale * r;
      const Vec3 b = p.a + p.scale.cwiseProduct(p.b - p.a);
      lo = p.a.cwiseMin(b) - rr;
      hi = p.a.cwiseMax(b) + rr;
    }
    p.box_lo = lo - Vec3::Constant(p.blend + 0.03);
    p.box_hi = hi + Vec3::Constant(p.blend + 0.03);
  }
}

Skeleton design() {
  Skeleton s;
  s.parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  auto& J = s.joints;
  // Left-side joints; the right side mirrors them.
  J[0] = Vec3(0.0, 0.945, 0.000);      // pelvis
  J[1] = Vec3(0.072, 0.855, 0.000);    // left_hip
  J[3] = Vec3(0.0, 1.065, -0.015);     // spine1
  J[4] = Vec3(0.098, 0.480, 0.006);    // left_knee
  J[6] = Vec3(0.0, 1.195, -0.005);     // spine2
  J[7] = Vec3(0.090, 0.082, -0.040);   // left_ankle
  J[9] = Vec3(0.0, 1.255, 0.000);      // spine3
  J[10] = Vec3(0.112, 0.024, 0.085);   // left_foot (ball of the foot)
  J[12] = Vec3(0.0, 1.460, -0.025);    // neck
  J[13] = Vec3(0.075, 1.375, -0.012);  // left_collar
  J[15] = Vec3(0.0, 1.545, 0.025);     // head
  J[16] = Vec3(0.175, 1.395, -0.022);  // left_shoulder
  J[18] = Vec3(0.435, 1.385, -0.035);  // left_elbow
  J[20] = Vec3(0.685, 1.388, -0.035);  // left_wrist
  J[22] = Vec3(0.772, 1.385, -0.040);  // left_hand (knuckles)
  for (int l : {1, 4, 7, 10, 13, 16, 18, 20, 22}) J[l + 1] = mirror(J[l]);

  // Segments owned by each joint (see Skeleton).
  const Vec3 head_top(0.0, kStature, 0.0);
  const Vec3 finger_tip(0.868, 1.384, -0.042);
  const Vec3 toe_tip(0.116, 0.022, 0.160);
  for (int k = 0; k < kNumJoints; ++k) s.bone_a[k] = J[k];
  auto set_b = [&](int k, const Vec3& b) { s.bone_b[k] = b; };
  // The pelvis segment starts at crotch level so radial changes of the pelvis
  // region are horizontal.
  s.bone_a[0] = Vec3(0.0, 0.80, -0.01);
  set_b(0, J[3]);
  set_b(3, J[6]);
  set_b(6, J[9]);
  set_b(9, J[12]);
  set_b(12, J[15]);
  set_b(15, head_top);
  for (int side = 0; side < 2; ++side) {
    auto m = [&](const Vec3& p) { return side == 0 ? p : mirror(p); };
    set_b(1 + side, J[4 + side]);
    set_b(4 + side, J[7 + side]);
    set_b(7 + side, J[10 + side]);
    set_b(10 + side, m(toe_tip));
    set_b(13 + side, J[16 + side]);
    set_b(16 + side, J[18 + side]);
    set_b(18 + side, J[20 + side]);
    set_b(20 + side, J[22 + side]);
    set_b(22 + side, m(finger_tip));
  }

  // Torso: (y, half width, front z, back z), crotch to the base of the neck.
  s.loft = {
      {0.780, 0.060, 0.030, -0.050}, {0.815, 0.140, 0.075, -0.105},
      {0.870, 0.170, 0.095, -0.128}, {0.950, 0.160, 0.098, -0.108},
      {1.050, 0.138, 0.094, -0.088}, {1.150, 0.148, 0.104, -0.094},
      {1.250, 0.162, 0.118, -0.100}, {1.340, 0.166, 0.104, -0.098},
      {1.410, 0.135, 0.060, -0.085}, {1.450, 0.070, 0.030, -0.070},
  };

  Builder B{s};
  const Vec3 flat_y(1.0, 0.42, 1.0);  // palm: thin in y when the palm faces down
  // Head and neck.
  B.mid(cone(Vec3(0, 1.38, -0.028), 0.060, Vec3(0, 1.56, -0.010), 0.052, 0.02, kTrunk));
  B.mid(ellipsoid(Vec3(0, 1.625, -0.005), Vec3(0.077, 0.100, 0.098), 0.03, kTrunk));
  B.mid(ellipsoid(Vec3(0, 1.562, 0.030), Vec3(0.058, 0.060, 0.068), 0.025, kTrunk));
  B.mid(cone(Vec3(0, 1.625, 0.086), 0.011, Vec3(0, 1.594, 0.104), 0.016, 0.015, kTrunk));
  B.both(ellipsoid(Vec3(0.076, 1.600, -0.012), Vec3(0.014, 0.030, 0.020), 0.008, kTrunk));
  // Shoulders (trapezius to deltoid) and buttocks.
  B.both(cone(Vec3(0.02, 1.405, -0.035), 0.058, Vec3(0.165, 1.392, -0.024), 0.052, 0.03, kTrunk));
  B.both(ellipsoid(Vec3(0.068, 0.860, -0.060), Vec3(0.085, 0.095, 0.072), 0.03, kTrunk));
  // Arms.
  B.both(ellipsoid(Vec3(0.190, 1.392, -0.022), Vec3(0.070, 0.062, 0.060), 0.03, kArmL));
  B.both(cone(J[16], 0.050, J[18], 0.037, 0.02, kArmL));
  B.both(ellipsoid(Vec3(0.300, 1.388, -0.026), Vec3(0.110, 0.045, 0.048), 0.02, kArmL));
  B.both(cone(J[18], 0.037, J[20], 0.027, 0.015, kArmL, Vec3(1.0, 0.80, 1.0)));
  B.both(ellipsoid(Vec3(0.510, 1.388, -0.035), Vec3(0.100, 0.038, 0.046), 0.02, kArmL));
  B.both(cone(Vec3(0.700, 1.388, -0.036), 0.040, Vec3(0.790, 1.385, -0.040), 0.043, 0.02, kArmL,
              flat_y));
  B.both(cone(Vec3(0.790, 1.385, -0.040), 0.040, Vec3(0.842, 1.384, -0.042), 0.030, 0.012, kArmL,
              flat_y));
  B.both(cone(Vec3(0.715, 1.384, -0.010), 0.014, Vec3(0.770, 1.380, 0.022), 0.011, 0.012, kArmL));
  // Legs.
  B.both(cone(Vec3(0.090, 0.845, -0.006), 0.086, J[4], 0.052, 0.03, kLegL));
  B.both(cone(J[4], 0.049, J[7], 0.031, 0.035, kLegL));
  B.both(ellipsoid(Vec3(0.100, 0.355, -0.018), Vec3(0.050, 0.110, 0.054), 0.03, kLegL));
  // Foot: a flattened cone reaching 6 mm below the floor, cut flat there (soles).
  B.both(cone(Vec3(0.090, 0.020, -0.052), 0.040, Vec3(0.112, 0.020, 0.125), 0.040, 0.02, kLegL,
              Vec3(1.0, 0.65, 1.0)));
  B.both(cone(J[7], 0.034, Vec3(0.104, 0.048, 0.070), 0.030, 0.02, kLegL));
  finish_primitives(s);
  return s;
}

}  // namespace

const Skeleton& skeleton() {
  static const Skeleton s = design();
  return s;
}

}  // namespace mvfit::mannequin
