// Where a real 2D detector puts the keypoints that are not anatomical joints it
// can see: OpenPose-style hips sit on the hip's outline above the joint and the
// neck at the base of the neck between the shoulders, not at the model's joints.
// Each such point is the mean of a fixed set of skin vertices (chosen on the rest
// mesh), so it follows the posed surface as skinning moves it:
// - LHip / RHip: skin vertices of that side in a 4 cm slab centred 5 cm above the
//   hip joint, lateral of the hip joint (the flank over the greater trochanter);
//   their centroid lies inside the outline, above and lateral of the hip joint.
// - Neck: skin vertices within 7 cm of the mid-line in a 4 cm slab at the height
//   of the shoulder joints (the base of the neck / top of the sternum).
// - MidHip: the mean of the two hips, as OpenPose defines it.
// The rest-pose offsets from the model's joints are reported (describe()).
#pragma once

#include <string>
#include <vector>

#include "core/layout/layout.hpp"
#include "core/model/model.hpp"

namespace bench {

class DetectorPoints {
 public:
  DetectorPoints(const mvfit::Model& model, const mvfit::Layout& layout);
  // Overwrites the keypoints this class defines (rows of `keypoints`, layout
  // order) from the posed vertices.
  void apply(const mvfit::MatX3& posed_vertices, mvfit::MatX3& keypoints) const;
  std::string describe() const;

 private:
  struct Point {
    int keypoint = -1;
    std::vector<int> vertices;
    std::string note;
  };
  std::vector<Point> points_;
  int mid_hip_ = -1, lhip_ = -1, rhip_ = -1;
};

}  // namespace bench
