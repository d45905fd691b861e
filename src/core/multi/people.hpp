// Multi-person capture, frame after frame: association across views
// (associate.hpp), tracking with stable ids (tracker.hpp), and one body per
// confirmed track - its own Fitter (warm starts, the shape estimated over its
// first frames and then held) and its own Take for the whole-take refinement.
// Frames of a tentative track are kept and fitted when it is confirmed, so a
// person's fits start at the first frame they were seen; ghosts of the
// association (tracks never confirmed) are never fitted.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <vector>

#include "core/fit/fitter.hpp"
#include "core/multi/associate.hpp"
#include "core/multi/tracker.hpp"
#include "core/take/take.hpp"

namespace mvfit::multi {

// What every track's fitter is made of (a template fitter's configuration).
struct FitSetup {
  std::shared_ptr<const Model> model;
  fit::FitOptions options;
  fit::FitLayout layout;
  std::shared_ptr<const fit::PosePrior> prior;
  fit::JointLimits limits;
};

struct PeopleOptions {
  AssociateOptions associate;
  TrackOptions track;
  int min_fit_keypoints = 6;  // triangulated keypoints a frame needs to be fitted (as `mvfit fit`)
  int shape_frames = 10;      // each track's fitter: shape averaged over its first N fits, then held
  bool keep_take = true;      // a take per track, for refine()
  take::TakeOptions take;     // the takes' options (fps: track.fps)

  void validate() const;  // Errc::inval naming the bad field
};

struct TrackFrame {
  int frame = 0;
  bool observed = false;         // false: a gap (the track was live but unseen)
  std::vector<int> detection;    // per view: the person's index within that view's detections, -1 if none
  std::vector<double> kp2d;      // V x K x 3: the observations triangulated
  std::vector<TriPoint> points;  // K
  bool fitted = false;           // a usable per-frame fit
  fit::FitResult fit;            // the per-frame fit (when attempted)
  bool refined = false;          // the take has refined this frame
};

struct PersonTrack {
  int uid = 0, id = -1;
  bool live = true;
  int last_seen = 0;
  std::deque<TrackFrame> frames;  // consecutive frames from the first held
  std::unique_ptr<fit::Fitter> fitter;
  std::unique_ptr<take::Take> take;
  int take_first = 0, take_end = 0;  // tracker frames [take_first, take_end) were added to the take
  bool held_options = false;  // the fitter's options switched for its held shape (People::hold_shape_options)
  const TrackFrame* at(int frame) const;
  TrackFrame* at(int frame);
};

struct PeopleReport {
  AssociateReport association;
  int people = 0;              // associated this frame
  int observed = 0;            // confirmed tracks observed this frame
  int confirmed = 0, ended = 0;  // tracks confirmed / ended by this frame
  int fits = 0, fits_failed = 0;
  double tracking_seconds = 0, fit_seconds = 0;
};

class People {
 public:
  // setup null: association and tracking only. Errc::inval for bad options, an
  // empty rig, num_keypoints <= 0 or differing from the setup's layout.
  People(const Rig& rig, int num_keypoints, std::unique_ptr<FitSetup> setup, const PeopleOptions& options);
  ~People();

  // Frames are numbered 0, 1, ... in the order added.
  PeopleReport add_frame(const Frame2D& frame);
  int num_frames() const { return frames_; }
  int num_keypoints() const { return k_; }
  bool fitting() const { return setup_ != nullptr; }
  const PeopleOptions& options() const { return opts_; }
  void set_take_options(const take::TakeOptions& o);  // validated; every take, now and later

  // Confirmed tracks held (live or ended, not released), by id.
  std::vector<int> ids() const;
  const PersonTrack* find(int id) const;
  // Ids of the confirmed tracks observed in the last frame, ascending.
  std::vector<int> observed_ids() const;
  // Per detection of the last frame: the id of its track, -1 if none.
  const std::vector<int>& assignment() const { return assignment_; }

  // Refines the track's take over frames [first, last) (clipped to the frames
  // it holds). Errc::notfound (no such id), inval (no take, empty range),
  // nodata (nothing fitted in range).
  take::RefineReport refine(int id, int first, int last);
  // The track's body in a frame: the refined estimate if refined, else the
  // per-frame fit. Errc::notfound, nodata (not fitted there, not held).
  fit::FitResult result(int id, int frame);
  // Frees what frames before `before` hold (their results can no longer be
  // read) and the tracks that ended before it.
  void release(int before);

 private:
  static constexpr int kHeldPresolveFactor = 4;  // hold_shape_options
  static constexpr int kHeldIpoptIter = 10;
  void fit_frame(PersonTrack& t, TrackFrame& f);
  static void hold_shape_options(PersonTrack& t);
  void start_fitting(PersonTrack& t);
  PersonTrack* find_mutable(int id);

  Associator assoc_;
  Tracker tracker_;
  std::unique_ptr<FitSetup> setup_;
  std::vector<Camera> cameras_;
  PeopleOptions opts_;
  int V_, k_;
  int frames_ = 0;
  std::map<int, std::unique_ptr<PersonTrack>> tracks_;  // by uid
  std::vector<int> assignment_;
};

}  // namespace mvfit::multi
