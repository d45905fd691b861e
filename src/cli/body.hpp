// Body evaluation through the public API: posed mesh, joints and a layout's
// keypoints (mvfit_layout_keypoints: joints, landmarks, offsets, blends) for
// given parameters.
#pragma once

#include <string>
#include <vector>

#include "util.hpp"

namespace mvcli {

struct Params {
  Params() = default;
  explicit Params(int num_joints) : pose(3 * static_cast<size_t>(num_joints), 0.0) {}
  std::vector<double> betas;          // model's B
  std::vector<double> pose;           // 3J axis-angle, the model's joint order
  std::vector<double> trans = std::vector<double>(3, 0.0);
  std::vector<double> expression;     // SMPL-X's psi as fitted (empty on models without)
};

class BodyEval {
 public:
  BodyEval(const mvfit_model* model, const mvfit_layout* layout);
  int num_vertices() const { return nv_; }
  int num_betas() const { return nb_; }
  int num_keypoints() const { return nk_; }
  int num_joints() const { return nj_; }  // J, the model's
  const std::vector<int32_t>& faces() const { return faces_; }
  const std::vector<int32_t>& edges() const { return edges_; }  // layout skeleton, E x 2
  // Fills vertices (N x 3), joints (J x 3) and layout keypoints (K x 3; NaN for
  // a keypoint whose landmark the model lacks).
  void evaluate(const Params& p, std::vector<double>* vertices, std::vector<double>* joints,
                std::vector<double>* keypoints) const;

 private:
  const mvfit_model* model_;
  const mvfit_layout* layout_;
  int nv_ = 0, nb_ = 0, nk_ = 0, nj_ = 0;
  std::vector<int32_t> faces_, edges_;
};

}  // namespace mvcli
