// A small random but valid SMPL-style model for white-box tests (any N, B).
#pragma once

#include <random>

#include "core/model/model.hpp"

namespace mvfit_test {

// SMPL's kinematic tree.
inline const std::vector<int>& smpl_parents() {
  static const std::vector<int> p = {-1, 0,  0,  0,  1,  2,  3,  4,  5,  6,  7,  8,
                                     9,  9,  9,  12, 13, 14, 16, 17, 18, 19, 20, 21};
  return p;
}

inline mvfit::Model small_model(int n, int b, unsigned seed = 7, int faces = 20) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.01, 1.0);
  std::uniform_int_distribution<int> vid(0, n - 1);
  mvfit::Model m;
  m.v_template.resize(n, 3);
  for (int k = 0; k < m.v_template.size(); ++k) m.v_template.data()[k] = u(rng);
  m.shapedirs.resize(3 * n, b);
  for (int k = 0; k < m.shapedirs.size(); ++k) m.shapedirs.data()[k] = 0.1 * u(rng);
  m.posedirs.resize(3 * n, (9 * (mvfit::kSmplJoints - 1)));
  for (int k = 0; k < m.posedirs.size(); ++k) m.posedirs.data()[k] = 0.01 * u(rng);
  m.j_regressor.resize(mvfit::kSmplJoints, n);
  for (int k = 0; k < m.j_regressor.size(); ++k) m.j_regressor.data()[k] = pos(rng);
  for (int j = 0; j < mvfit::kSmplJoints; ++j) m.j_regressor.row(j) /= m.j_regressor.row(j).sum();
  m.weights.resize(n, mvfit::kSmplJoints);
  for (int k = 0; k < m.weights.size(); ++k) m.weights.data()[k] = pos(rng);
  for (int i = 0; i < n; ++i) m.weights.row(i) /= m.weights.row(i).sum();
  m.parents = smpl_parents();
  m.faces.resize(faces, 3);
  for (int k = 0; k < m.faces.size(); ++k) m.faces.data()[k] = vid(rng);
  m.landmark_names = {"nose", "left_heel", "right_heel"};
  m.landmark_vertices = {0, n / 2, n - 1};
  m.name = "small";
  return m;
}

}  // namespace mvfit_test
