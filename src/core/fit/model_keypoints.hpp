// Model keypoints K(beta, theta) + gamma for a FitLayout, with Jacobians, on top
// of mvfit::Kinematics (cost independent of the vertex count: only the joints
// and the layout's few landmark vertices are evaluated).
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "core/fit/fit_layout.hpp"
#include "core/model/kinematics.hpp"

namespace mvfit::fit {

struct KeypointEval {
  MatX3 points;     // K x 3 (rows of unattached keypoints are zero)
  MatX d_pose;      // 3K x 3J
  MatX d_betas;     // 3K x num_betas
};

// The keypoint offsets that can be estimated (ModelKeypoints with
// free_offsets): the layout's offset terms grouped by kind, a left/right pair
// sharing one group mirrored in x (hips, shoulders), so a take can learn where
// its detector puts each kind of point (docs/fitting.md, "Keypoint offsets").
struct OffsetGroup {
  int frame = -1;          // the frame joint (left one of a pair)
  std::array<double, 3> offset{0.0, 0.0, 0.0};  // the layout's offset, left side
  bool central = false;    // on the mid-line: no x component
  // The largest source weight of its terms: a group value moves the keypoint
  // of that weight by itself (the neck's blend term of weight 0.5 changes its
  // offset by twice the value), so bounds and priors are in keypoint units.
  double weight = 1.0;
};

class ModelKeypoints {
 public:
  // Throws mvfit::Error(inval) if a source names a joint or vertex out of range.
  // free_offsets: the parameter vector ("betas" below) is num_betas shape
  // coefficients followed by 3 values per offset group (metres, in its frame,
  // left side; x unused for a central group): the group's offsets change by
  // the values / OffsetGroup::weight.
  // num_expression: expression coefficients (the face stage) between the shape
  // coefficients and the offset values: the parameter vector is then [shape,
  // expression, offsets].
  ModelKeypoints(const Model& model, const FitLayout& layout, int num_betas, bool free_offsets = false,
                 int num_expression = 0);
  void evaluate(const double* betas, const double* pose, const double* trans,
                bool with_jacobians, KeypointEval& out);
  // Posed J joints of the last evaluate() (with trans).
  const MatX3& joints() const { return eval_.joints; }
  const FitLayout& layout() const { return layout_; }
  // Shape coefficients and offset values: the length of evaluate()'s betas.
  int num_betas() const { return kin_.num_coefficients() + num_offset_params(); }
  int num_shape_betas() const { return kin_.num_betas(); }
  int num_expression() const { return kin_.num_expression(); }
  int num_offset_params() const { return 3 * static_cast<int>(groups_.size()); }
  const std::vector<OffsetGroup>& offset_groups() const { return groups_; }
  // The offset (metres, in its frame joint's axes) of keypoint k's first joint
  // source that carries one, with the offset values in betas (num_betas()
  // values) applied; false if it has none.
  bool source_offset(int k, const double* betas, double out[3]) const;
  const Model& model() const { return kin_.model(); }
  KeypointEval make_eval() const;
  // Held mode (Kinematics::hold; the hand stage): the coefficients and every
  // joint but free_joints held at (betas, pose). evaluate_held() then gives
  // evaluate()'s points at pose (only the free joints' values read) with d_pose
  // over the free joints' values only (3K x 3F, column 3 f + i for value i of
  // free_joints[f]) and d_betas empty. Throws mvfit::Error(inval) for a bad
  // free_joints (Kinematics::hold) or evaluate_held() before any hold().
  void hold(const double* betas, const double* pose, const std::vector<int>& free_joints);
  void evaluate_held(const double* pose, const double* trans, bool with_jacobians, KeypointEval& out);
  KeypointEval make_held_eval() const;

 private:
  struct Term {
    int row = 0;  // 0..J-1 joint, J+ point index
    double weight = 1.0;
    bool has_offset = false;         // joint + Q_frame offset
    int frame = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<int> frame_chain;    // frame and its ancestors: their rotations turn the offset
    int group = -1;                  // free_offsets: its OffsetGroup
    Eigen::Vector3d mirror = Eigen::Vector3d::Ones();  // group value -> this term's (x sign, 0 central)
  };
  void make_groups(const Model& model);
  // The keypoints from a Kinematics evaluation ev; cols[a]: the first of joint
  // a's 3 pose columns in out.d_pose (and ev's), -1 for none.
  void assemble(const PoseEval& ev, const double* betas, bool with_jacobians, const std::vector<int>& cols,
                KeypointEval& out) const;
  std::vector<OffsetGroup> groups_;
  FitLayout layout_;
  std::vector<std::vector<Term>> terms_;  // per keypoint
  Kinematics kin_;
  PoseEval eval_;
  std::vector<int> full_cols_;              // 3a for every joint a
  PoseEval held_eval_;                      // held mode's
  std::vector<int> held_cols_;              // held mode: joint -> its first free column, -1
  std::vector<double> held_betas_;          // hold()'s coefficients
};

// The keypoints a result reports (fit.h): the evaluated points with NaN rows
// for keypoints the model cannot attach (their evaluation is a zero row).
inline MatX3 reported_keypoints(const FitLayout& layout, const MatX3& points) {
  MatX3 out = points;
  for (int k = 0; k < out.rows(); ++k)
    if (!layout.keypoints[static_cast<size_t>(k)].attached())
      out.row(k).setConstant(std::numeric_limits<double>::quiet_NaN());
  return out;
}

}  // namespace mvfit::fit
