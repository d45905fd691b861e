// Model keypoints K(beta, theta) + gamma for a FitLayout, with Jacobians, on top
// of mvfit::Kinematics (cost independent of the vertex count: only the joints
// and the layout's few landmark vertices are evaluated).
#pragma once

#include <limits>
#include <vector>

#include "core/fit/fit_layout.hpp"
#include "core/model/kinematics.hpp"

namespace mvfit::fit {

struct KeypointEval {
  MatX3 points;     // K x 3 (rows of unattached keypoints are zero)
  MatX d_pose;      // 3K x 3J
  MatX d_betas;     // 3K x num_betas
};

class ModelKeypoints {
 public:
  // Throws mvfit::Error(inval) if a source names a joint or vertex out of range.
  ModelKeypoints(const Model& model, const FitLayout& layout, int num_betas);
  void evaluate(const double* betas, const double* pose, const double* trans,
                bool with_jacobians, KeypointEval& out);
  // Posed J joints of the last evaluate() (with trans).
  const MatX3& joints() const { return eval_.joints; }
  const FitLayout& layout() const { return layout_; }
  int num_betas() const { return kin_.num_betas(); }
  const Model& model() const { return kin_.model(); }
  KeypointEval make_eval() const;

 private:
  struct Term {
    int row = 0;  // 0..J-1 joint, J+ point index
    double weight = 1.0;
    bool has_offset = false;         // joint + Q_frame offset
    int frame = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<int> frame_chain;    // frame and its ancestors: their rotations turn the offset
  };
  FitLayout layout_;
  std::vector<std::vector<Term>> terms_;  // per keypoint
  Kinematics kin_;
  PoseEval eval_;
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
