// Choosing, per frame, the one person that is consistent across views when a
// detector reports several (a bystander, a reflection), instead of the first in
// each file. Greedy and linear-ish in people x views:
//  1. seeds: every pair of views and every pair of their candidates is
//     triangulated; a pair whose median reprojection error (over keypoints
//     triangulated from both) is below max_error_px is a seed; the best
//     max_seeds seeds are kept (tracking adds track_px_per_m x the median 3D
//     distance to the previous frame's points to a seed's cost);
//  2. growth: from each seed, repeatedly add the (view, candidate) whose 2D
//     keypoints best match the projection of the current 3D points (median px),
//     if below max_error_px, and re-triangulate;
//  3. the grown set using the most views wins, then the lowest cost.
// A seed whose growth reaches a set an earlier seed's growth went through stops
// there: growth is deterministic, so it would end where that one ended, with the
// same cost, which never replaces an equal one (same result, less work).
// Cost: O(V^2 P^2) seed triangulations + O(seeds V^2 P) growth steps, for V views
// and P candidates per view. A view with no matching candidate is left out
// (missing), never filled with someone else.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/camera/rig.hpp"
#include "core/layout/keypoint_sequence.hpp"
#include "core/triangulate/triangulate.hpp"

namespace mvfit {

struct SelectOptions {
  // A view joins when its median reprojection error is below this. It must cover
  // detector noise plus calibration error (the Pose2Sim demo's calibration leaves
  // 10-25 px per view) yet stay well under the image distance between two
  // people (hundreds of px for a bystander).
  double max_error_px = 50.0;
  int min_keypoints = 5;        // keypoints a seed / a joining view must share
  int max_seeds = 8;            // seeds grown per frame
  bool track = true;            // prefer the person closest to the previous frame's 3D
  double track_px_per_m = 100.0;  // 3D jump (m) -> cost (px) when tracking
  TriangulateOptions triangulation;  // every triangulation here (robust: only for Selection::tri)

  void validate() const;  // Errc::inval naming the bad field
};

struct Selection {
  std::vector<int> person;   // per view: chosen candidate index, -1 = none
  int views_used = 0;
  int keypoints_triangulated = 0;
  double error_px = 0;       // median reprojection error of the chosen set; NaN if none
  std::vector<Eigen::Vector3d> points;  // K, NaN where missing (for tracking)
  // The triangulation of the chosen views (K entries), exactly what a
  // Triangulator with the options' triangulation (robust mode included) gives
  // for the filled frame, so a caller need not triangulate it again (the choice
  // itself is made without the robust mode). Not found: every keypoint missing.
  std::vector<TriPoint> tri;
  bool found() const { return views_used >= 2; }
};

// Copies the chosen candidate of each view into out, [view][keypoint][x, y, c]
// (views x K x 3 doubles); a view with choice -1 (or out of range) gets zeros:
// a missing observation.
void fill_frame(const std::vector<ViewPeople>& views, const std::vector<int>& choice,
                int num_keypoints, double* out);

class PersonSelector {
 public:
  // Errc::inval for bad options or an empty rig.
  PersonSelector(const Rig& rig, int num_keypoints, const SelectOptions& options = {});

  // views.size() must equal the rig size (Errc::inval otherwise) and every
  // candidate must have num_keypoints keypoints (Errc::shape). previous: the last
  // frame's selection for tracking (may be null). Not found: every person -1.
  // with_tri: fill Selection::tri (else it is left partial).
  Selection select(const std::vector<ViewPeople>& views, const Selection* previous,
                   bool with_tri = false);

 private:
  struct Grown;
  double view_error(int view, const Person2D& p, const std::vector<TriPoint>& X, int* n) const;
  void triangulate(const std::vector<ViewPeople>& views, const std::vector<int>& choice,
                   std::vector<TriPoint>& out);
  double set_error(const std::vector<ViewPeople>& views, const std::vector<int>& choice,
                   const std::vector<TriPoint>& X, int* n) const;

  void make_robust(std::vector<TriPoint>& tri);

  Triangulator tri_;
  Triangulator robust_;  // the options' own mode, for Selection::tri
  int k_;
  SelectOptions opts_;
  std::vector<double> frame_;  // views x K x 3 workspace
};

// Selects a person in every frame of a sequence (tracking from one frame to the
// next when options.track). rig.size() must equal seq.num_views().
std::vector<Selection> select_sequence(const KeypointSequence& seq, const Rig& rig,
                                       const SelectOptions& options = {});

}  // namespace mvfit
