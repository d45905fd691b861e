// Tracking people in 3D from frame to frame with stable ids: each live track
// predicts its keypoints by a constant-velocity model (the median per-keypoint
// velocity, smoothed); the frame's people are matched to the tracks one-to-one
// (Hungarian) on the median distance of the keypoints both have, within a gate
// that widens by max_speed for every frame a track went unseen (and is
// tighter for tentative tracks). A person no
// track takes starts a tentative track; it gets its id after min_hits
// consecutive frames (a ghost of the association rarely lasts), a tentative
// track that misses a frame is dropped, and a confirmed one survives
// max_missed unseen frames (occlusion, a person briefly in fewer than two
// views) before it ends. Ids are never reused.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/triangulate/triangulate.hpp"

namespace mvfit::multi {

struct TrackOptions {
  double fps = 30;           // frame rate: the speeds below are per second
  double gate_m = 0.5;       // a match moves the keypoints at most this much from the prediction (median)
  // The gate of a tentative track (plus max_speed / fps before its velocity is
  // known): a person's keypoints land within centimetres of their constant-
  // velocity prediction, the association's ghosts (false detections two or
  // three views agree on by chance) rarely this close to one of the last frame.
  double tentative_gate_m = 0.12;
  double max_speed_mps = 3;  // the gate widens by this per second unseen
  int max_missed = 15;       // frames a confirmed track survives unseen (the grace period)
  int min_hits = 3;          // consecutive frames before a track is confirmed and gets its id
  // ... when it was seen by three views or more at least once; a track seen by
  // two views only needs this many (pairs of false detections two views agree
  // on, the association's ghosts, can line up for a few frames by chance in a
  // frame with hundreds of them; a real person seen by two cameras only, as
  // the Pose2Sim demo's bystander, just waits a few frames longer).
  int min_hits_two_views = 6;
  int max_people = 0;        // at most this many confirmed tracks at a time (0: no limit)

  void validate() const;  // Errc::inval naming the bad field
};

struct Track {
  int uid = 0;               // internal, unique (tentative tracks too)
  int id = -1;               // public id once confirmed, -1 before
  std::vector<Eigen::Vector3d> points;  // K: last position of each keypoint (NaN: never seen)
  std::vector<int> seen;     // K: the frame each keypoint was last seen
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // metres per frame
  int first_frame = 0, last_frame = 0;
  int hits = 0;              // consecutive frames matched
  int observations = 0;      // frames matched in all
  int max_views = 0;         // most views of a person it was matched to
  int misses = 0;            // consecutive frames unseen
  bool confirmed() const { return id >= 0; }
};

class Tracker {
 public:
  Tracker(int num_keypoints, const TrackOptions& options = {});
  const TrackOptions& options() const { return opts_; }

  // One frame's people (each num_keypoints points) and the number of views
  // each was seen by (empty: three or more). Returns, per person, the uid of
  // its track, new or continued (a tentative track stays tentative while
  // max_people confirmed tracks are live). Frames must increase. Throws
  // Errc::shape (a person of another size, views of another count), inval
  // (frame not after the last).
  std::vector<int> update(const std::vector<const std::vector<TriPoint>*>& people, const std::vector<int>& views,
                          int frame);

  // The live tracks (tentative and confirmed) after the last update.
  const std::vector<Track>& tracks() const { return tracks_; }
  const Track* find(int uid) const;
  // The uids of the tracks the last update ended or dropped.
  const std::vector<Track>& ended() const { return ended_; }
  // uids confirmed by the last update (they got their id in this frame).
  const std::vector<int>& confirmed_now() const { return confirmed_now_; }

 private:
  double distance(const Track& t, const std::vector<TriPoint>& p, int frame) const;
  void observe(Track& t, const std::vector<TriPoint>& p, int views, int frame);

  int k_;
  TrackOptions opts_;
  std::vector<Track> tracks_, ended_;
  std::vector<int> confirmed_now_;
  int next_uid_ = 0, next_id_ = 0, last_frame_ = -1;
};

}  // namespace mvfit::multi
