// Ground-truth motions for the accuracy benchmark: eight pose sequences designed
// by hand (not drawn from any prior the fitter uses), played by a few subjects
// with different shapes, in a y-up world with the feet on the floor.
#pragma once

#include <string>
#include <vector>

#include "core/model/model.hpp"

namespace bench {

struct BodyParams {
  std::vector<double> betas;  // 10
  double pose[72] = {0};      // SMPL axis-angle, joint 0 = global orientation
  double trans[3] = {0};      // metres
};

struct Motion {
  std::string name;     // table column, e.g. "walk"
  std::vector<BodyParams> frames;
};

// The motion names in table order.
const std::vector<std::string>& motion_names();

// Subject s (0..3): a fixed shape vector (|beta_i| <= 1.6).
std::vector<double> subject_betas(int s);

// Motion m (index into motion_names) as `frames` frames spanning 2 seconds,
// played by subject m % 4. Body poses are clamped strictly inside the fitter's
// joint limits (the truth must be reachable); the lowest foot joint is put
// 8 cm above the floor y = 0 in every frame.
Motion make_motion(const mvfit::Model& model, int m, int frames);

}  // namespace bench
