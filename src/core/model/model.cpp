// Model invariants (validate), derived members (finalize) and small lookups.
//
// validate() is the single gate every model passes (file loader, the embedded
// default, tests): the first breach throws mvfit::Error with a code that says what kind
// of breach it is and a message naming the array, the expected and the actual
// shape, or the offending row / index.
#include "core/model/model.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "core/common/error.hpp"

namespace mvfit {
namespace {

std::string dims(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + " x " + std::to_string(c);
}

template <class M>
void check_shape(const M& m, const char* key, Eigen::Index rows, Eigen::Index cols,
                 const std::string& expected) {
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols))
    fail(Errc::shape, std::string(key) + ": expected " + expected + ", got " +
                          dims(m.rows(), m.cols()));
}

template <class M>
void check_finite(const M& m, const char* key) {
  const double* p = m.data();
  const Eigen::Index n = m.size();
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!std::isfinite(p[k])) {
      // Row-major storage: k = row * cols + col.
      const Eigen::Index r = k / m.cols(), c = k % m.cols();
      std::ostringstream s;
      s << key << ": non-finite value " << p[k] << " at row " << r << ", column " << c;
      fail(Errc::nonfinite, s.str());
    }
  }
}

void check_tree(const std::vector<int>& parents) {
  if (parents.size() != static_cast<size_t>(kNumJoints))
    fail(Errc::shape, "parents: expected " + std::to_string(kNumJoints) + " entries, got " +
                          std::to_string(parents.size()));
  if (parents[0] != -1)
    fail(Errc::tree, "parents: joint 0 must be the root (parent -1), got parent " +
                         std::to_string(parents[0]));
  for (int k = 1; k < kNumJoints; ++k) {
    const int p = parents[k];
    if (p == -1)
      fail(Errc::tree, "parents: joint " + std::to_string(k) +
                           " is a second root (parent -1); only joint 0 may be a root");
    if (p < 0 || p >= kNumJoints)
      fail(Errc::tree, "parents: joint " + std::to_string(k) + " has out-of-range parent " +
                           std::to_string(p) + " (valid: 0.." + std::to_string(kNumJoints - 1) +
                           ")");
    if (p == k) fail(Errc::tree, "parents: joint " + std::to_string(k) + " is its own parent");
  }
  // Every chain must reach the root within kNumJoints steps, otherwise it loops.
  for (int k = 1; k < kNumJoints; ++k) {
    int j = k, steps = 0;
    while (j != 0) {
      j = parents[j];
      if (++steps > kNumJoints)
        fail(Errc::tree, "parents: joint " + std::to_string(k) +
                             " is on a cycle (its ancestors never reach joint 0)");
    }
  }
}

}  // namespace

int Model::find_landmark(const std::string& landmark_name) const {
  for (size_t i = 0; i < landmark_names.size(); ++i)
    if (landmark_names[i] == landmark_name) return static_cast<int>(i);
  return -1;
}

const char* joint_name(int joint) {
  // smplx's JOINT_NAMES for the 24 SMPL joints, in SMPL order.
  static const char* const kNames[kNumJoints] = {
      "pelvis",         "left_hip",       "right_hip",   "spine1",      "left_knee",
      "right_knee",     "spine2",         "left_ankle",  "right_ankle", "spine3",
      "left_foot",      "right_foot",     "neck",        "left_collar", "right_collar",
      "head",           "left_shoulder",  "right_shoulder", "left_elbow", "right_elbow",
      "left_wrist",     "right_wrist",    "left_hand",   "right_hand"};
  if (joint < 0 || joint >= kNumJoints) return nullptr;
  return kNames[joint];
}

void validate(const Model& m) {
  const Eigen::Index n = m.v_template.rows();
  if (n <= 0) fail(Errc::shape, "v_template: expected N x 3 with N >= 1, got 0 x 3");
  const std::string ns = std::to_string(n), n3 = std::to_string(3 * n);

  // Shapes first, so every later check can index safely.
  check_shape(m.shapedirs, "shapedirs", 3 * n, -1, "3N x B = " + n3 + " x B (N = " + ns + ")");
  if (m.posedirs.size() > 0 || m.posedirs.rows() > 0 || m.posedirs.cols() > 0)  // empty: none
    check_shape(m.posedirs, "posedirs", 3 * n, kNumPoseFeatures,
                "3N x 207 = " + dims(3 * n, kNumPoseFeatures) + " (N = " + ns +
                    "), or empty for none");
  check_shape(m.j_regressor, "J_regressor", kNumJoints, n,
              "24 x N = " + dims(kNumJoints, n));
  check_shape(m.weights, "weights", n, kNumJoints, "N x 24 = " + dims(n, kNumJoints));
  if (m.landmark_names.size() != m.landmark_vertices.size())
    fail(Errc::shape, "landmark_names has " + std::to_string(m.landmark_names.size()) +
                          " entries but landmark_vertices has " +
                          std::to_string(m.landmark_vertices.size()));

  check_finite(m.v_template, "v_template");
  check_finite(m.shapedirs, "shapedirs");
  check_finite(m.posedirs, "posedirs");
  check_finite(m.j_regressor, "J_regressor");
  check_finite(m.weights, "weights");

  check_tree(m.parents);

  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = m.weights.row(i).sum();
    if (std::abs(s - 1.0) > 1e-3) {
      std::ostringstream o;
      o.precision(9);
      o << "weights: row " << i << " sums to " << s << ", expected 1 +- 1e-3";
      fail(Errc::weights, o.str());
    }
  }

  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = m.faces(f, c);
      if (v < 0 || v >= n)
        fail(Errc::inval, "f: face " + std::to_string(f) + " has vertex index " +
                              std::to_string(v) + " out of range 0.." + std::to_string(n - 1));
    }

  std::set<std::string> seen;
  for (size_t i = 0; i < m.landmark_names.size(); ++i) {
    const std::string& name = m.landmark_names[i];
    if (name.empty()) fail(Errc::inval, "landmark_names: entry " + std::to_string(i) + " is empty");
    if (!seen.insert(name).second)
      fail(Errc::inval, "landmark_names: '" + name + "' appears more than once");
    const int v = m.landmark_vertices[i];
    if (v < 0 || v >= n)
      fail(Errc::inval, "landmark_vertices: landmark '" + name + "' (entry " +
                            std::to_string(i) + ") has vertex " + std::to_string(v) +
                            " out of range 0.." + std::to_string(n - 1));
  }
}

void finalize(Model& m) {
  const Eigen::Index n = m.v_template.rows(), b = m.shapedirs.cols();
  m.j_template = m.j_regressor * m.v_template;
  // j_shapedirs row 3*j+c = sum_i J[j,i] * shapedirs[3*i+c, :]. Coordinate c of
  // every vertex is a strided view of shapedirs (row-major, outer stride 3B).
  m.j_shapedirs.setZero(3 * kNumJoints, b);
  if (b > 0) {
    using Strided = Eigen::Map<const MatX, 0, Eigen::OuterStride<>>;
    for (int c = 0; c < 3; ++c) {
      Strided s(m.shapedirs.data() + c * b, n, b, Eigen::OuterStride<>(3 * b));
      const MatX js = m.j_regressor * s;  // 24 x B
      for (int j = 0; j < kNumJoints; ++j) m.j_shapedirs.row(3 * j + c) = js.row(j);
    }
  }
  // Breadth-first from the root: each parent precedes its children.
  m.order.clear();
  m.order.push_back(0);
  for (size_t head = 0; head < m.order.size(); ++head)
    for (int k = 1; k < kNumJoints; ++k)
      if (m.parents[k] == m.order[head]) m.order.push_back(k);
}

}  // namespace mvfit
