// mvfit::Model: an SMPL-family body model in memory (design.md section 2).
//
// Arrays follow the SMPL .npz layout exactly, converted to double and stored
// row-major, so io/npz can copy them straight in and tests can compare with smplx.
// A Model is immutable once finalize() has run and may be shared by any number of
// threads (all evaluation state lives in mvfit::Kinematics workspaces).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace mvfit {

using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatX3i = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A model has J joints on any tree rooted at joint 0 (SMPL 24, SMPL-H 52, SMPL-X
// 55, MANO 16, ...): pose vectors are 3J axis-angle values, the pose blend
// shapes have 9 (J - 1) features (R_k - I of joints 1..J-1, row-major).
constexpr int kSmplJoints = 24;         // SMPL's kinematic tree (the default body)
constexpr int kMaxJoints = 1024;        // a sanity bound for files, far above any body model

struct Model {
  // --- data as in the .npz (shapes given with N = vertices, B = shape dirs) ---
  MatX3 v_template;   // N x 3
  MatX shapedirs;     // 3N x B; row 3*i+c is vertex i, coordinate c (npz (N,3,B))
  // SMPL-X's expression directions, 3N x E (row 3*i+c as shapedirs; smplx's
  // expr_dirs); empty (0 x 0) for models without expressions. The coefficients
  // are unit-variance PCA scores, like the betas.
  MatX exprdirs;
  MatX posedirs;      // 3N x 9(J-1); row 3*i+c (npz (N,3,9(J-1))); or empty (0 x 0): no pose
                      // correctives, stored and evaluated at no cost (the default body)
  MatX j_regressor;   // J x N (dense)
  MatX weights;       // N x J skinning weights, rows sum to 1
  std::vector<int> parents;  // J entries, parents[0] == -1, parents[k] < k not required
  // J distinct names ("pelvis", ..., "left_index1", ...). Empty before finalize()
  // means default_joint_names(J).
  std::vector<std::string> joint_names;
  MatX3i faces;       // F x 3 vertex indices (0-based)
  // Named landmark vertices (nose, left_big_toe, ...). Empty if none known.
  std::vector<std::string> landmark_names;
  std::vector<int> landmark_vertices;
  // Landmarks inside a triangle (SMPL-X's face: lmk_faces_idx, lmk_bary_coords):
  // landmark i = sum_k landmark_bary[i][k] * vertex landmark_tri[i][k], and
  // landmark_vertices[i] is the heaviest of the three. Empty: every landmark is
  // its vertex; else one entry per landmark ({v, v, v}, {1, 0, 0} for a vertex).
  std::vector<std::array<int, 3>> landmark_tri;
  std::vector<std::array<double, 3>> landmark_bary;
  std::string name;   // free text, e.g. "makehuman" (the default) or the file name

  // --- derived by finalize(); never written elsewhere ---
  MatX3 j_template;     // J x 3 = J_regressor * v_template
  MatX j_shapedirs;     // 3J x B = J_regressor * shapedirs (row 3*j+c)
  MatX j_exprdirs;      // 3J x E = J_regressor * exprdirs (row 3*j+c)
  std::vector<int> order;  // joints in an order where each parent precedes its children

  int num_vertices() const { return static_cast<int>(v_template.rows()); }
  int num_betas() const { return static_cast<int>(shapedirs.cols()); }
  int num_expression() const { return static_cast<int>(exprdirs.cols()); }
  int num_faces() const { return static_cast<int>(faces.rows()); }
  int num_landmarks() const { return static_cast<int>(landmark_names.size()); }
  int num_joints() const { return static_cast<int>(parents.size()); }
  int num_pose_params() const { return 3 * num_joints(); }
  int num_pose_features() const { return 9 * (num_joints() - 1); }
  // Landmark i's triangle and weights: landmark_tri / landmark_bary, or
  // ({v, v, v}, {1, 0, 0}) with v = landmark_vertices[i] when there are none.
  // Inline: the layout area reads it without linking mvfit_model.
  void landmark_triangle(int i, std::array<int, 3>& tri, std::array<double, 3>& w) const {
    if (static_cast<size_t>(i) < landmark_tri.size()) {
      tri = landmark_tri[size_t(i)];
      w = landmark_bary[size_t(i)];
    } else {
      const int v = landmark_vertices[size_t(i)];
      tri = {v, v, v};
      w = {1.0, 0.0, 0.0};
    }
  }
  // Index of a landmark by name, or -1.
  int find_landmark(const std::string& landmark_name) const;
  // Index of a joint by name (exact), or -1.
  int find_joint(const std::string& joint) const;
};

// SMPL's name of joint k (smplx JOINT_NAMES: "pelvis", "left_hip", ...), or
// nullptr if k is not in 0..23. Static storage.
const char* joint_name(int joint);

// The joint names a model of `num_joints` joints gets when its file names none,
// by the joint count of the SMPL family as smplx orders them: 24 SMPL, 52 SMPL-H
// (22 body joints, 15 left-hand and 15 right-hand joints), 55 SMPL-X (22 body
// joints, jaw, eyes, hands), 16 MANO (wrist and 15 finger joints); any other
// count "joint_0", "joint_1", ...
std::vector<std::string> default_joint_names(int num_joints);

// Checks every invariant of a model and throws mvfit::Error with a precise code
// and message (Errc::shape, nonfinite, tree, weights, inval) on the first breach.
void validate(const Model& model);

// Computes the derived members. Call after validate(); idempotent.
void finalize(Model& model);

}  // namespace mvfit
