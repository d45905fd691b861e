// Cross-view association of one frame: which detections, in which views, are
// the same person (docs/multi.md). Three steps:
//  1. matching: epipolar affinities between every two detections of different
//     views (affinity.hpp), then MVPose's multi-way matching with cycle
//     consistency (multiway.hpp); a group seen in two or more views is a
//     person, triangulated robustly (a view whose keypoint disagrees is
//     dropped per keypoint);
//  2. completion: every detection left over (in a view the person lacks, a
//     fragment, a duplicate) is compared with each person's projected 3D
//     points; per view, one-to-one (Hungarian) on the median reprojection
//     error below join_px, a detection joins the person it matches best in a
//     view that person lacks, and a fragment or duplicate in a view its best
//     match has fills that view's missing keypoints (within fragment_px);
//  3. people whose 3D points coincide (one person split in two groups) are
//     merged; a person needs min_keypoints triangulated keypoints.
// Detections of people seen in one view only stay unassigned.
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "core/camera/rig.hpp"
#include "core/multi/affinity.hpp"
#include "core/multi/frame.hpp"
#include "core/multi/multiway.hpp"
#include "core/triangulate/triangulate.hpp"

namespace mvfit::multi {

struct AssociateOptions {
  AffinityOptions affinity;
  MultiwayOptions matching;
  TriangulateOptions triangulation;  // for each person (robust by default)
  // Completion: median reprojection error below which a detection joins. It
  // must cover detector noise plus calibration error (the Pose2Sim demo's
  // calibration leaves 10-40 px in a view), as mvfit_select_options'
  // max_error_px; people nearer each other in an image go by the best match.
  double join_px = 50;
  // A fragment or duplicate fills a person's gaps in a view the person has when
  // it matches within this (tighter: it adds keypoints no other view checks).
  double fragment_px = 25;
  int min_join = 3;          // keypoints a completion compares
  double merge_m = 0.15;     // people whose points lie this close (median, metres) are one
  int min_keypoints = 5;     // triangulated keypoints a person needs
  // Views a person needs. 2: anyone two cameras agree on (a pair of false
  // detections can agree by chance; tracking drops such ghosts, which do not
  // last); 3: fewer ghosts, but people seen by two cameras only are lost.
  int min_views = 2;

  void validate() const;  // Errc::inval naming the bad field
};

struct Person {
  std::vector<int> detection;  // per view: the frame's detection index, -1 if none
  std::vector<int> fragments;  // further detections whose keypoints filled gaps
  std::vector<double> kp2d;    // V x K x 3: the observations triangulated
  std::vector<TriPoint> points;  // K
  int views = 0;               // views with a detection
  int triangulated = 0;        // keypoints with status ok
  double error_px = 0;         // mean reprojection error over the triangulated keypoints
};

struct AssociateReport {
  int detections = 0;          // in the frame
  int assigned = 0;            // of those, in a person (fragments included)
  MultiwayReport matching;
  double seconds = 0;          // the whole association (affinity, matching, triangulation)
};

class Associator {
 public:
  // Errc::inval for an empty rig, too many cameras, bad options.
  Associator(const Rig& rig, const AssociateOptions& options = {});

  const AssociateOptions& options() const { return opts_; }
  void set_options(const AssociateOptions& options);  // validates

  // People of a frame, most views first. person_of (may be null) receives, per
  // detection of the frame, the index of its person or -1. Throws Errc::inval
  // (view count differs from the rig), shape (keypoint count <= 0).
  std::vector<Person> run(const Frame2D& frame, std::vector<int>* person_of = nullptr,
                          AssociateReport* report = nullptr);

 private:
  void triangulate(Person& p);
  // Median reprojection error of detection d's keypoints against p's points
  // (*n compared).
  double error_to(const Person& p, const double* det, int view, int* n) const;
  Eigen::Vector4d box_of(const double* det, double margin) const;
  void project_boxes(const std::vector<Person>& people);
  int best_person(const std::vector<Person>& people, const double* det, const Eigen::Vector4d& dbox, int view,
                  double* err) const;
  void complete(const Frame2D& f, std::vector<Person>& people, std::vector<char>& used);
  void merge(std::vector<Person>& people);

  Triangulator tri_;
  Affinity affinity_;
  AssociateOptions opts_;
  int V_ = 0, K_ = 0;
  std::vector<Eigen::Vector4d> boxes_;  // [person * V + view]: projected image box (complete())
};

}  // namespace mvfit::multi
