// White-box tests of the embedded default model (mannequin): topology of the
// mesh, stature and shape directions, joint regressor, skinning weights,
// landmarks, tree, determinism and validation. The checks here re-derive every
// property from the model's arrays (they do not reuse the generator's own
// topology helpers).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "core/model/mannequin.hpp"
#include "core/model/mannequin_impl.hpp"
#include "core/model/model.hpp"

// cmocka last: its fail() macro would clash with mvfit::fail and libstdc++.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

using mvfit::MatX;
using mvfit::MatX3;
using mvfit::Model;
using Vec3 = Eigen::Vector3d;

namespace {

const Model& M() { return mvfit::default_model(); }

MatX3 shaped(const Model& m, int dir, double beta) {
  MatX3 v = m.v_template;
  for (int i = 0; i < m.num_vertices(); ++i)
    for (int c = 0; c < 3; ++c) v(i, c) += beta * m.shapedirs(3 * i + c, dir);
  return v;
}

double stature(const MatX3& v) { return v.col(1).maxCoeff() - v.col(1).minCoeff(); }

double volume(const Model& m, const MatX3& v) {
  double vol = 0.0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 a = v.row(m.faces(f, 0)), b = v.row(m.faces(f, 1)), c = v.row(m.faces(f, 2));
    vol += a.dot(b.cross(c));
  }
  return vol / 6.0;
}

MatX3 joints(const Model& m, const MatX3& v) { return m.j_regressor * v; }

Vec3 face_normal(const Model& m, const MatX3& v, int f) {
  const Vec3 a = v.row(m.faces(f, 0)), b = v.row(m.faces(f, 1)), c = v.row(m.faces(f, 2));
  return (b - a).cross(c - a);
}

Vec3 designed_joint(int j) {
  return mvfit::mannequin::skeleton().joints[j] + Vec3(0, mvfit::mannequin::kDesignToModelY, 0);
}

}  // namespace

static void test_closed_oriented_manifold(void** state) {
  (void)state;
  const Model& m = M();
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.faces(f, c), b = m.faces(f, (c + 1) % 3);
      assert_true(a != b);
      ++directed[{a, b}];
    }
  // Every edge is in exactly two faces, traversed once in each direction.
  for (const auto& [e, n] : directed) {
    assert_int_equal(n, 1);
    auto rev = directed.find({e.second, e.first});
    assert_true(rev != directed.end());
    assert_int_equal(rev->second, 1);
  }
  const long edges = static_cast<long>(directed.size()) / 2;
  const long euler = m.num_vertices() - edges + m.num_faces();
  assert_int_equal(euler, 2);
  // Every vertex is used; one connected component (flood fill over edges).
  std::vector<std::vector<int>> nb(m.num_vertices());
  for (const auto& [e, n] : directed) nb[e.first].push_back(e.second);
  std::vector<char> seen(m.num_vertices(), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  int count = 0;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    ++count;
    for (int w : nb[v])
      if (!seen[w]) seen[w] = 1, stack.push_back(w);
  }
  assert_int_equal(count, m.num_vertices());
}

static void test_size_volume_and_stature(void** state) {
  (void)state;
  const Model& m = M();
  assert_true(m.num_vertices() >= 3000 && m.num_vertices() <= 7000);
  assert_string_equal(m.name.c_str(), "mannequin");
  const double vol = volume(m, m.v_template);
  std::printf("# V=%d F=%d volume=%.4f m^3 stature=%.4f m\n", m.num_vertices(), m.num_faces(), vol,
              stature(m.v_template));
  assert_true(vol > 0.05 && vol < 0.09);  // outward orientation, adult body volume
  const double h = stature(m.v_template);
  assert_true(h >= 1.65 && h <= 1.75);
  // T-pose: arm span (finger tip to finger tip) close to stature, arms level.
  const double span = m.v_template.col(0).maxCoeff() - m.v_template.col(0).minCoeff();
  assert_true(std::abs(span - h) < 0.08);
  const MatX3 J = joints(m, m.v_template);
  assert_true(std::abs(J(20, 1) - J(16, 1)) < 0.03);
  // Feet point forward: toes well in front of the ankles.
  assert_true(J(10, 2) > J(7, 2) + 0.08);
}

static void test_stature_direction(void** state) {
  (void)state;
  const Model& m = M();
  const double h0 = stature(m.v_template);
  const double lo = stature(shaped(m, 0, -3.0)), hi = stature(shaped(m, 0, 3.0));
  std::printf("# stature at beta1 = -3, 0, +3: %.4f %.4f %.4f\n", lo, h0, hi);
  assert_true(std::abs(lo - 1.50) < 0.02);
  assert_true(std::abs(hi - 1.95) < 0.02);
}

// Every single direction at +-3 sigma stays a plausible person: positive
// volume within adult limits, stature in range, no face flipped against the
// template, and joints still ordered top to bottom.
static void test_extreme_shapes_plausible(void** state) {
  (void)state;
  const Model& m = M();
  for (int d = 0; d < m.num_betas(); ++d)
    for (double b : {-3.0, 3.0}) {
      const MatX3 v = shaped(m, d, b);
      const double vol = volume(m, v), h = stature(v);
      int flipped = 0;
      for (int f = 0; f < m.num_faces(); ++f)
        if (face_normal(m, v, f).dot(face_normal(m, m.v_template, f)) <= 0) ++flipped;
      std::printf("# beta%d=%+.0f: stature %.3f volume %.4f flipped %d\n", d + 1, b, h, vol, flipped);
      assert_true(vol > 0.03 && vol < 0.14);
      assert_true(h > 1.45 && h < 2.0);
      if (d != 0) assert_true(std::abs(h - stature(m.v_template)) < 0.03);
      assert_true(flipped <= m.num_faces() / 500);
      const MatX3 J = joints(m, v);
      assert_true(J(15, 1) > J(12, 1) && J(12, 1) > J(9, 1) && J(9, 1) > J(0, 1));
      assert_true(J(0, 1) > J(4, 1) && J(4, 1) > J(7, 1));
      assert_true(J(16, 0) > 0.1 && J(17, 0) < -0.1);  // arms still apart
    }
}

// Each direction does what docs/model.md says (sign and rough size per sigma).
static void test_direction_semantics(void** state) {
  (void)state;
  const Model& m = M();
  auto delta = [&](int d, auto measure) {
    return measure(shaped(m, d, 1.0)) - measure(m.v_template);
  };
  auto dist = [&](int a, int b) {
    return [=, &m](const MatX3& v) {
      const MatX3 J = joints(m, v);
      return (J.row(a) - J.row(b)).norm();
    };
  };
  auto vol = [&](const MatX3& v) { return volume(m, v); };
  std::printf("# per sigma: girth dV %.4f, legs %.4f trunk %.4f, shoulders %.4f, hips %.4f, arm %.4f\n",
              delta(1, vol), delta(2, dist(1, 7)), delta(2, dist(0, 12)), delta(3, dist(16, 17)),
              delta(4, dist(1, 2)), delta(5, dist(16, 20)));
  assert_true(delta(1, vol) > 0.003);                          // girth
  const double leg = delta(2, dist(1, 7)), trunk = delta(2, dist(0, 12));
  assert_true(leg > 0.015 && trunk < -0.005);                 // legs vs trunk
  assert_true(delta(3, dist(16, 17)) > 0.015);                // shoulder width
  assert_true(delta(4, dist(1, 2)) > 0.015);                  // hip width
  assert_true(delta(5, dist(16, 20)) > 0.015);                // arm length
  auto head = [](const MatX3& v) { return v.col(1).maxCoeff(); };
  assert_true(delta(6, head) > 0.004);                        // head size
  auto depth_at = [&](double y0) {
    return [=, &m](const MatX3& v) {
      double zmax = -1, zmin = 1;
      for (int i = 0; i < m.num_vertices(); ++i)
        if (std::abs(v(i, 1) - y0) < 0.02 && std::abs(v(i, 0)) < 0.05)
          zmax = std::max(zmax, v(i, 2)), zmin = std::min(zmin, v(i, 2));
      return zmax - zmin;
    };
  };
  const double chest_y = designed_joint(9).y(), belly_y = designed_joint(3).y() - 0.06;
  assert_true(delta(7, depth_at(chest_y)) > 0.01);            // chest depth
  assert_true(delta(8, depth_at(belly_y)) > 0.006);           // belly
  auto width_at = [&](double y0) {
    return [=, &m](const MatX3& v) {
      double lo = 1, hi = -1;
      for (int i = 0; i < m.num_vertices(); ++i)
        if (std::abs(v(i, 1) - y0) < 0.02 && std::abs(v(i, 0)) < 0.3)
          lo = std::min(lo, v(i, 0)), hi = std::max(hi, v(i, 0));
      return hi - lo;
    };
  };
  const double hip_y = designed_joint(1).y() + 0.015;
  std::printf("# beta10: chest width %+.4f, hip width %+.4f; beta5 hip width %+.4f per sigma\n",
              delta(9, width_at(chest_y)), delta(9, width_at(hip_y)), delta(4, width_at(hip_y)));
  assert_true(delta(9, width_at(chest_y)) > 0.01);            // upper body broader
  assert_true(delta(9, width_at(hip_y)) < -0.01);             // lower body narrower
  assert_true(delta(4, width_at(hip_y)) > 0.02);              // hip width at the surface
  // Directions are roughly independent: |cos| between any two below 0.5, except
  // stature vs leg length (both move most vertices up) and shoulder width vs arm
  // length (both move the hands out): those keep the other measure fixed instead
  // of being orthogonal in vertex space (docs/model.md).
  for (int a = 0; a < m.num_betas(); ++a)
    for (int b = a + 1; b < m.num_betas(); ++b) {
      const double c = m.shapedirs.col(a).dot(m.shapedirs.col(b)) /
                       (m.shapedirs.col(a).norm() * m.shapedirs.col(b).norm());
      if (std::abs(c) >= 0.3) std::printf("# cos(beta%d, beta%d) = %.3f\n", a + 1, b + 1, c);
      const bool paired = (a == 0 && b == 2) || (a == 3 && b == 5);
      assert_true(std::abs(c) < (paired ? 0.8 : 0.5));
    }
}

static void test_joint_regressor(void** state) {
  (void)state;
  const Model& m = M();
  const MatX3 J = joints(m, m.v_template);
  double worst = 0.0;
  for (int j = 0; j < mvfit::kNumJoints; ++j) {
    assert_true(std::abs(m.j_regressor.row(j).sum() - 1.0) < 1e-9);
    assert_true(m.j_regressor.row(j).minCoeff() >= 0.0);
    int used = 0;
    for (int i = 0; i < m.num_vertices(); ++i) {
      if (m.j_regressor(j, i) == 0.0) continue;
      ++used;
      // Local: only vertices near the joint take part.
      assert_true((m.v_template.row(i) - J.row(j)).norm() < 0.25);
    }
    assert_true(used >= 8);
    worst = std::max(worst, (J.row(j).transpose() - designed_joint(j)).norm());
    // finalize() computed the same joints.
    assert_true((m.j_template.row(j) - J.row(j)).norm() < 1e-12);
  }
  std::printf("# worst regressed joint error %.2e m\n", worst);
  assert_true(worst < 0.003);
  // Anatomical placement: hip joints inside the pelvis, knees between hips and
  // ankles, shoulders inside the shoulder, head above neck, left is +x.
  assert_true(J(1, 0) > 0.04 && J(1, 0) < 0.11 && J(2, 0) < -0.04);
  assert_true(J(1, 1) < J(0, 1) && J(1, 1) > J(4, 1));
  assert_true(J(16, 0) > 0.12 && J(16, 0) < 0.22);
  assert_true(J(15, 1) > J(12, 1));
}

static void test_skinning_weights(void** state) {
  (void)state;
  const Model& m = M();
  const int n = m.num_vertices();
  int blended = 0, influences_hi = 0;
  for (int i = 0; i < n; ++i) {
    assert_true(std::abs(m.weights.row(i).sum() - 1.0) < 1e-9);
    assert_true(m.weights.row(i).minCoeff() >= 0.0);
    int k = 0;
    for (int j = 0; j < mvfit::kNumJoints; ++j) k += m.weights(i, j) > 0;
    assert_true(k >= 1 && k <= 4);
    if (k > 3) ++influences_hi;
    if (m.weights.row(i).maxCoeff() < 0.9) ++blended;
  }
  std::printf("# blended vertices (max weight < 0.9): %d of %d; 4 influences: %d\n", blended, n,
              influences_hi);
  assert_true(blended > n / 10);        // smooth, not rigid segments
  assert_true(influences_hi < n / 4);   // mostly 1-3 influences
  // Near the knees and elbows every vertex is blended between the two bones.
  const MatX3 J = joints(m, m.v_template);
  for (int j : {4, 5, 18, 19}) {
    int nearby = 0, mixed = 0;
    for (int i = 0; i < n; ++i) {
      if ((m.v_template.row(i) - J.row(j)).norm() > 0.07) continue;
      const auto& sk = mvfit::mannequin::skeleton();
      const Vec3 axis = (sk.bone_b[j] - sk.bone_a[j]).normalized();
      if (std::abs((m.v_template.row(i) - J.row(j)).dot(axis.transpose())) > 0.01) continue;
      ++nearby;
      mixed += m.weights.row(i).maxCoeff() < 0.9;
    }
    assert_true(nearby > 5);
    assert_true(mixed == nearby);
  }
  // Neighbouring vertices have close weights (L1 distance along any edge).
  double worst = 0.0;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.faces(f, c), b = m.faces(f, (c + 1) % 3);
      worst = std::max(worst, (m.weights.row(a) - m.weights.row(b)).cwiseAbs().sum());
    }
  std::printf("# worst weight jump along an edge (L1): %.3f\n", worst);
  assert_true(worst < 0.5);
}

static void test_landmarks(void** state) {
  (void)state;
  const Model& m = M();
  const char* names[] = {"nose", "right_eye", "left_eye", "right_ear", "left_ear", "head_top",
                         "left_big_toe", "left_small_toe", "left_heel", "right_big_toe",
                         "right_small_toe", "right_heel"};
  for (const char* n : names) {
    const int k = m.find_landmark(n);
    assert_true(k >= 0);
    assert_true(m.landmark_vertices[k] >= 0 && m.landmark_vertices[k] < m.num_vertices());
  }
  auto P = [&](const char* n) -> Vec3 {
    return m.v_template.row(m.landmark_vertices[m.find_landmark(n)]).transpose();
  };
  const MatX3 J = joints(m, m.v_template);
  const Vec3 head = J.row(15).transpose();
  assert_true(P("nose").z() > head.z() + 0.06);
  assert_true(std::abs(P("nose").x()) < 0.01);
  assert_true(P("nose").y() > head.y() && P("nose").y() < P("head_top").y() - 0.08);
  assert_true(P("left_eye").x() > 0.015 && P("right_eye").x() < -0.015);
  assert_true(P("left_eye").y() > P("nose").y());
  assert_true(P("left_eye").z() < P("nose").z() && P("left_eye").z() > head.z() + 0.03);
  assert_true(P("left_ear").x() > 0.06 && P("right_ear").x() < -0.06);
  assert_true(P("left_ear").z() < P("left_eye").z() - 0.05);
  assert_true(P("head_top").y() == m.v_template.col(1).maxCoeff());
  for (const char* s : {"left_", "right_"}) {
    const std::string p(s);
    const int ankle = p == "left_" ? 7 : 8;
    const double sx = p == "left_" ? 1.0 : -1.0;
    const Vec3 big = P((p + "big_toe").c_str()), small = P((p + "small_toe").c_str());
    const Vec3 heel = P((p + "heel").c_str());
    assert_true(big.z() > heel.z() + 0.2 && small.z() > heel.z() + 0.15);
    assert_true(heel.z() < J(ankle, 2) - 0.03);
    assert_true(sx * small.x() > sx * big.x());  // small toe is lateral
    assert_true(big.y() < J(ankle, 1) && heel.y() < J(ankle, 1));
  }
}

static void test_tree_and_validation(void** state) {
  (void)state;
  const Model& m = M();
  const int smpl[24] = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  assert_int_equal(static_cast<int>(m.parents.size()), 24);
  for (int k = 0; k < 24; ++k) assert_int_equal(m.parents[k], smpl[k]);
  assert_int_equal(m.num_betas(), 10);
  assert_int_equal(static_cast<int>(m.posedirs.cols()), mvfit::kNumPoseFeatures);
  mvfit::validate(m);  // throws on any breach
  // A broken copy is rejected (the gate is real).
  Model bad = m;
  bad.weights(0, 0) += 0.5;
  bool threw = false;
  try {
    mvfit::validate(bad);
  } catch (const std::exception&) {
    threw = true;
  }
  assert_true(threw);
}

static void test_deterministic(void** state) {
  (void)state;
  const Model a = mvfit::make_mannequin();
  const Model& b = M();
  auto same = [](const auto& x, const auto& y) {
    return x.rows() == y.rows() && x.cols() == y.cols() &&
           std::memcmp(x.data(), y.data(), sizeof(*x.data()) * x.size()) == 0;
  };
  assert_true(same(a.v_template, b.v_template));
  assert_true(same(a.faces, b.faces));
  assert_true(same(a.shapedirs, b.shapedirs));
  assert_true(same(a.weights, b.weights));
  assert_true(same(a.j_regressor, b.j_regressor));
  assert_true(a.landmark_vertices == b.landmark_vertices);
  assert_true(a.landmark_names == b.landmark_names);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_closed_oriented_manifold),
      cmocka_unit_test(test_size_volume_and_stature),
      cmocka_unit_test(test_stature_direction),
      cmocka_unit_test(test_extreme_shapes_plausible),
      cmocka_unit_test(test_direction_semantics),
      cmocka_unit_test(test_joint_regressor),
      cmocka_unit_test(test_skinning_weights),
      cmocka_unit_test(test_landmarks),
      cmocka_unit_test(test_tree_and_validation),
      cmocka_unit_test(test_deterministic),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
