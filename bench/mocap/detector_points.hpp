// Where a real 2D detector puts the keypoints that are not anatomical joints it
// can see: OpenPose-style hips sit on the hip's outline above the joint and the
// neck at the base of the neck between the shoulders, not at the model's joints.
// Each such point is the mean of a fixed set of skin vertices (chosen on the rest
// mesh), so it follows the posed surface as skinning moves it:
// - LHip / RHip: the skin vertices of that side's half of the body in a 4 cm slab
//   centred 5 cm above the hip joint (the hip's outline); their centroid lies
//   3.8 cm lateral, 4.7 cm above and 2.1 cm behind the model's hip joint at rest,
//   as on Shelf, where the detector's hips sit 4-7 cm above the annotated hips
//   and the model's hip joints 3-4 cm medial of the detector's.
// - Neck: the midpoint of the detector's two shoulder points (the layout's), as
//   a COCO-trained detector defines it (COCO has no neck: OpenPose's training
//   data derives it from the shoulders). Until 2026-12-18 it was the skin
//   centroid at the shoulder joints' height near the mid-line, 2.6 cm below the
//   midpoint of the same detector's shoulders, which no such detector does.
// - MidHip: the mean of the two hips, as OpenPose defines it.
// The rest-pose offsets from the model's joints are reported (describe()).
#pragma once

#include <string>
#include <vector>

#include "core/fit/fit_layout.hpp"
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
  // Redefines those keypoints of a fit layout (same order) as the same vertex
  // means: an oracle layout that knows where this detector puts them.
  void attach(mvfit::fit::FitLayout& layout) const;

 private:
  struct Point {
    int keypoint = -1;
    std::vector<int> vertices;
    std::string note;
  };
  std::vector<Point> points_;
  int mid_hip_ = -1, lhip_ = -1, rhip_ = -1, neck_ = -1, lsho_ = -1, rsho_ = -1;
  std::string neck_note_;
};

}  // namespace bench
