// A deterministic random but valid SMPL-like model for white-box tests.
//
// N vertices scattered around SMPL-like rest joints on SMPL's kinematic tree (or
// any tree given as parents, joints placed by random steps from their parents),
// smooth-ish skinning weights (home joint, its parent and one random joint) or
// one-hot weights, a joint regressor averaging each joint's home vertices,
// random shape and pose directions. The same seed gives the same model on every
// machine (own splitmix64 generator, no <random> distributions). The model is
// validated and finalized.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/model/model.hpp"

namespace mvfit::testing {

struct RandomModelOptions {
  int num_vertices = 240;
  int num_betas = 10;
  uint64_t seed = 1;
  bool one_hot_weights = false;
  double posedirs_scale = 0.02;  // 0 gives all-zero pose blend shapes
  double shapedirs_scale = 0.02;
  std::vector<int> parents;      // empty: SMPL's 24-joint tree and joint table
};

// A random tree of n joints rooted at 0 whose parents are not in index order
// (joint k's parent may come after it), as a model file may hold them.
inline std::vector<int> random_tree(int n, uint64_t seed);

inline const std::vector<int>& smpl_parents() {
  static const std::vector<int> p = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8,
                                     9,  9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  return p;
}

// splitmix64: tiny, portable, deterministic.
class TestRng {
 public:
  explicit TestRng(uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 0x1234567ull) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int index(int n) { return static_cast<int>(next() % static_cast<uint64_t>(n)); }

 private:
  uint64_t s_;
};

// Approximate SMPL rest joints (metres, y up, +x the body's left).
inline const double (&smpl_like_joints())[24][3] {
  static const double j[24][3] = {
      {0, 0.93, 0},         {0.06, 0.84, 0},       {-0.06, 0.84, 0},     {0, 1.04, 0},
      {0.10, 0.47, 0},      {-0.10, 0.47, 0},      {0, 1.17, 0},         {0.09, 0.07, -0.03},
      {-0.09, 0.07, -0.03}, {0, 1.22, 0.02},       {0.12, 0.02, 0.10},   {-0.12, 0.02, 0.10},
      {0, 1.44, -0.01},     {0.08, 1.35, 0},       {-0.08, 1.35, 0},     {0, 1.51, 0.04},
      {0.19, 1.37, -0.01},  {-0.19, 1.37, -0.01},  {0.44, 1.35, -0.03},  {-0.44, 1.35, -0.03},
      {0.69, 1.36, -0.03},  {-0.69, 1.36, -0.03},  {0.77, 1.35, -0.04},  {-0.77, 1.35, -0.04}};
  return j;
}

inline std::vector<int> random_tree(int n, uint64_t seed) {
  TestRng rng(seed);
  // A random labelling of a random recursive tree: node order[i]'s parent is an
  // earlier node of the order; joint 0 stays the root.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 1; --i) std::swap(order[i], order[1 + rng.index(i)]);
  std::vector<int> parents(n, -1);
  for (int i = 1; i < n; ++i) parents[order[i]] = order[rng.index(i)];
  return parents;
}

inline Model make_random_model(const RandomModelOptions& o = {}) {
  const int n = o.num_vertices, nb = o.num_betas;
  TestRng rng(o.seed);
  Model m;
  m.name = "random_model_" + std::to_string(o.seed);
  m.parents = o.parents.empty() ? smpl_parents() : o.parents;
  const int nj = static_cast<int>(m.parents.size());
  std::vector<std::array<double, 3>> jp(nj);
  if (o.parents.empty()) {
    for (int k = 0; k < nj; ++k)
      for (int c = 0; c < 3; ++c) jp[k][c] = smpl_like_joints()[k][c];
  } else {  // parents first, each a random step of 5-15 cm from its parent
    std::vector<int> done(nj, 0);
    done[0] = 1;
    jp[0] = {0.0, 0.9, 0.0};
    for (int pass = 0; pass < nj; ++pass)
      for (int k = 1; k < nj; ++k)
        if (!done[k] && done[m.parents[k]]) {
          for (int c = 0; c < 3; ++c) jp[k][c] = jp[m.parents[k]][c] + rng.uniform(-0.09, 0.09);
          done[k] = 1;
        }
  }
  m.v_template.resize(n, 3);
  m.weights.setZero(n, nj);
  m.j_regressor.setZero(nj, n);
  for (int i = 0; i < n; ++i) {
    const int h = i % nj;  // home joint: every joint has home vertices if n >= J
    for (int c = 0; c < 3; ++c) m.v_template(i, c) = jp[h][c] + rng.uniform(-0.06, 0.06);
    if (o.one_hot_weights) {
      m.weights(i, h) = 1.0;
    } else {
      m.weights(i, h) += 0.5 + 0.5 * rng.uniform();
      if (m.parents[h] >= 0) m.weights(i, m.parents[h]) += 0.4 * rng.uniform();
      m.weights(i, rng.index(nj)) += 0.2 * rng.uniform();
      if (i % 5 == 0) m.weights(i, rng.index(nj)) += 0.1 * rng.uniform();
      m.weights.row(i) /= m.weights.row(i).sum();
    }
    m.j_regressor(h, i) = 0.2 + rng.uniform();
  }
  for (int k = 0; k < nj; ++k) {
    const double s = m.j_regressor.row(k).sum();
    if (s > 0) m.j_regressor.row(k) /= s;
  }
  m.shapedirs.resize(3 * n, nb);
  for (int r = 0; r < 3 * n; ++r)
    for (int b = 0; b < nb; ++b) m.shapedirs(r, b) = o.shapedirs_scale * rng.uniform(-1.0, 1.0);
  m.posedirs.setZero(3 * n, m.num_pose_features());
  if (o.posedirs_scale != 0.0)
    for (int r = 0; r < 3 * n; ++r)
      for (int f = 0; f < m.num_pose_features(); ++f)
        m.posedirs(r, f) = o.posedirs_scale * rng.uniform(-1.0, 1.0);
  m.faces.resize(n >= 3 ? n - 2 : 0, 3);
  for (int f = 0; f + 2 < n; ++f) m.faces.row(f) << f, f + 1, f + 2;
  if (n > 30 && o.parents.empty()) {
    m.landmark_names = {"nose", "left_big_toe", "right_heel"};
    m.landmark_vertices = {15, 10 + 24, 8 + 24};
  }
  validate(m);
  finalize(m);
  return m;
}

}  // namespace mvfit::testing
