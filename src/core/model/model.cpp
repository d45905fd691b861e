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
  const int nj = static_cast<int>(parents.size());
  if (nj < 1 || nj > kMaxJoints)
    fail(Errc::shape, "parents: expected 1.." + std::to_string(kMaxJoints) + " joints, got " +
                          std::to_string(parents.size()));
  if (parents[0] != -1)
    fail(Errc::tree, "parents: joint 0 must be the root (parent -1), got parent " +
                         std::to_string(parents[0]));
  for (int k = 1; k < nj; ++k) {
    const int p = parents[k];
    if (p == -1)
      fail(Errc::tree, "parents: joint " + std::to_string(k) +
                           " is a second root (parent -1); only joint 0 may be a root");
    if (p < 0 || p >= nj)
      fail(Errc::tree, "parents: joint " + std::to_string(k) + " has out-of-range parent " +
                           std::to_string(p) + " (valid: 0.." + std::to_string(nj - 1) + ")");
    if (p == k) fail(Errc::tree, "parents: joint " + std::to_string(k) + " is its own parent");
  }
  // Every chain must reach the root within J steps, otherwise it loops.
  for (int k = 1; k < nj; ++k) {
    int j = k, steps = 0;
    while (j != 0) {
      j = parents[j];
      if (++steps > nj)
        fail(Errc::tree, "parents: joint " + std::to_string(k) +
                             " is on a cycle (its ancestors never reach joint 0)");
    }
  }
}

void check_joint_names(const std::vector<std::string>& names, int nj) {
  if (names.empty()) return;  // finalize() gives the defaults
  if (static_cast<int>(names.size()) != nj)
    fail(Errc::shape, "joint_names: " + std::to_string(names.size()) + " names for " +
                          std::to_string(nj) + " joints");
  std::set<std::string> seen;
  for (size_t k = 0; k < names.size(); ++k) {
    if (names[k].empty()) fail(Errc::inval, "joint_names: entry " + std::to_string(k) + " is empty");
    if (!seen.insert(names[k]).second)
      fail(Errc::inval, "joint_names: '" + names[k] + "' appears more than once");
  }
}

// smplx's JOINT_NAMES (SMPL-X order); SMPL-H is the same without jaw and eyes.
const char* const kSmplxNames[] = {
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
    "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar",
    "right_collar", "head", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_wrist", "right_wrist", "jaw", "left_eye_smplhf", "right_eye_smplhf"};
constexpr int kBodyJoints = 22;  // pelvis .. right_wrist, shared by SMPL, SMPL-H, SMPL-X
const char* const kFingers[] = {"index", "middle", "pinky", "ring", "thumb"};  // MANO's order

void add_hand(std::vector<std::string>& names, const std::string& prefix) {
  for (const char* f : kFingers)
    for (int k = 1; k <= 3; ++k) names.push_back(prefix + f + std::to_string(k));
}

}  // namespace

int Model::find_landmark(const std::string& landmark_name) const {
  for (size_t i = 0; i < landmark_names.size(); ++i)
    if (landmark_names[i] == landmark_name) return static_cast<int>(i);
  return -1;
}

int Model::find_joint(const std::string& joint) const {
  for (size_t i = 0; i < joint_names.size(); ++i)
    if (joint_names[i] == joint) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> default_joint_names(int num_joints) {
  std::vector<std::string> names;
  if (num_joints == kSmplJoints) {
    for (int k = 0; k < kSmplJoints; ++k) names.emplace_back(joint_name(k));
  } else if (num_joints == 52 || num_joints == 55) {  // SMPL-H, SMPL-X
    names.assign(kSmplxNames, kSmplxNames + (num_joints == 55 ? 25 : kBodyJoints));
    add_hand(names, "left_");
    add_hand(names, "right_");
  } else if (num_joints == 16) {  // MANO: either hand, so no side prefix
    names.emplace_back("wrist");
    add_hand(names, "");
  } else {
    for (int k = 0; k < num_joints; ++k) names.push_back("joint_" + std::to_string(k));
  }
  return names;
}

const char* joint_name(int joint) {
  // smplx's JOINT_NAMES for the 24 SMPL joints, in SMPL order.
  static const char* const kNames[kSmplJoints] = {
      "pelvis",         "left_hip",       "right_hip",   "spine1",      "left_knee",
      "right_knee",     "spine2",         "left_ankle",  "right_ankle", "spine3",
      "left_foot",      "right_foot",     "neck",        "left_collar", "right_collar",
      "head",           "left_shoulder",  "right_shoulder", "left_elbow", "right_elbow",
      "left_wrist",     "right_wrist",    "left_hand",   "right_hand"};
  if (joint < 0 || joint >= kSmplJoints) return nullptr;
  return kNames[joint];
}

// The barycentric landmarks (Model::landmark_tri / landmark_bary): one entry per
// landmark, vertices in range, weights finite and affine (sum 1), so a landmark
// moves rigidly with its triangle.
static void check_landmark_triangles(const Model& m) {
  if (m.landmark_tri.empty() && m.landmark_bary.empty()) return;
  const size_t nl = m.landmark_names.size();
  if (m.landmark_tri.size() != nl || m.landmark_bary.size() != nl)
    fail(Errc::shape, "landmark triangles: " + std::to_string(m.landmark_tri.size()) + " triangles and " +
                          std::to_string(m.landmark_bary.size()) + " barycentric rows for " +
                          std::to_string(nl) + " landmarks");
  for (size_t i = 0; i < nl; ++i) {
    const std::string where = "landmark '" + m.landmark_names[i] + "' (entry " + std::to_string(i) + ")";
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      const int v = m.landmark_tri[i][size_t(k)];
      if (v < 0 || v >= m.num_vertices())
        fail(Errc::inval, where + ": triangle vertex " + std::to_string(v) + " out of range 0.." +
                              std::to_string(m.num_vertices() - 1));
      const double w = m.landmark_bary[i][size_t(k)];
      if (!std::isfinite(w)) fail(Errc::nonfinite, where + ": a barycentric weight is not finite");
      sum += w;
    }
    if (std::abs(sum - 1.0) > 1e-4) {
      std::ostringstream o;
      o.precision(9);
      o << where << ": barycentric weights sum to " << sum << ", expected 1 +- 1e-4";
      fail(Errc::inval, o.str());
    }
  }
}

void validate(const Model& m) {
  const Eigen::Index n = m.v_template.rows();
  if (n <= 0) fail(Errc::shape, "v_template: expected N x 3 with N >= 1, got 0 x 3");
  const std::string ns = std::to_string(n), n3 = std::to_string(3 * n);

  // The tree first: it fixes J, and every later check can index safely.
  check_tree(m.parents);
  const int nj = m.num_joints(), nf = m.num_pose_features();
  const std::string js = std::to_string(nj);
  check_joint_names(m.joint_names, nj);
  check_shape(m.shapedirs, "shapedirs", 3 * n, -1, "3N x B = " + n3 + " x B (N = " + ns + ")");
  // The joint-sized matrices before posedirs: a tree of the wrong size is named
  // by them, not by the derived 9(J-1).
  check_shape(m.j_regressor, "J_regressor", nj, n,
              "J x N = " + dims(nj, n) + " (J = " + js + " parents)");
  check_shape(m.weights, "weights", n, nj, "N x J = " + dims(n, nj) + " (J = " + js + " parents)");
  if (m.exprdirs.size() > 0 || m.exprdirs.rows() > 0 || m.exprdirs.cols() > 0)  // empty: none
    check_shape(m.exprdirs, "exprdirs", 3 * n, -1, "3N x E = " + n3 + " x E (N = " + ns + "), or empty for none");
  if (m.posedirs.size() > 0 || m.posedirs.rows() > 0 || m.posedirs.cols() > 0)  // empty: none
    check_shape(m.posedirs, "posedirs", 3 * n, nf,
                "3N x 9(J-1) = " + dims(3 * n, nf) + " (N = " + ns + ", J = " + js +
                    "), or empty for none");
  if (m.landmark_names.size() != m.landmark_vertices.size())
    fail(Errc::shape, "landmark_names has " + std::to_string(m.landmark_names.size()) +
                          " entries but landmark_vertices has " +
                          std::to_string(m.landmark_vertices.size()));

  check_finite(m.v_template, "v_template");
  check_finite(m.shapedirs, "shapedirs");
  check_finite(m.exprdirs, "exprdirs");
  check_finite(m.posedirs, "posedirs");
  check_finite(m.j_regressor, "J_regressor");
  check_finite(m.weights, "weights");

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
  check_landmark_triangles(m);
}

namespace {

// out row 3*j+c = sum_i J[j,i] * dirs[3*i+c, :]. Coordinate c of every vertex is
// a strided view of dirs (row-major, outer stride 3B).
void regress_directions(const MatX& jr, const MatX& dirs, Eigen::Index n, Eigen::Index b, MatX& out) {
  const Eigen::Index nj = jr.rows();
  out.setZero(3 * nj, b);
  if (b == 0 || dirs.rows() != 3 * n) return;
  using Strided = Eigen::Map<const MatX, 0, Eigen::OuterStride<>>;
  for (int c = 0; c < 3; ++c) {
    Strided s(dirs.data() + c * b, n, b, Eigen::OuterStride<>(3 * b));
    const MatX js = jr * s;  // J x B
    for (Eigen::Index j = 0; j < nj; ++j) out.row(3 * j + c) = js.row(j);
  }
}

}  // namespace

void finalize(Model& m) {
  const Eigen::Index n = m.v_template.rows(), b = m.shapedirs.cols();
  m.j_template = m.j_regressor * m.v_template;
  const int nj = m.num_joints();
  if (m.joint_names.empty()) m.joint_names = default_joint_names(nj);
  regress_directions(m.j_regressor, m.shapedirs, n, b, m.j_shapedirs);
  regress_directions(m.j_regressor, m.exprdirs, n, m.exprdirs.cols(), m.j_exprdirs);
  // Breadth-first from the root: each parent precedes its children.
  m.order.clear();
  m.order.push_back(0);
  for (size_t head = 0; head < m.order.size(); ++head)
    for (int k = 1; k < nj; ++k)
      if (m.parents[k] == m.order[head]) m.order.push_back(k);
}

}  // namespace mvfit
