// Options of the whole-take refinement (docs/fitting.md, "Take refinement").
// Weights are per frame and in the units of the per-frame stage 2 (mm^2 for
// the 3D keypoints, px^2 per view for the 2D reprojection, nats for the pose
// prior), so a take refinement and a per-frame fit mean the same by them.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "core/take/spd_factor.hpp"

namespace mvfit::take {

struct TakeOptions {
  double fps = 30.0;             // frame rate: the smoothness terms are in physical units

  double pose_prior = 5.0;       // lambda_theta per frame (stage 2's)
  double shape = 100.0;          // lambda_beta per frame: the take's one shape has
                                 // F x lambda_beta |beta|^2 against F frames of data
  double keypoints = 1.0;        // per mm^2 of 3D keypoint error
  double keypoint_sigma_mm = 40; // Cauchy scale of the 3D term (0: squares)
  double reprojection = 3.0;     // per px^2 and view (0: off; needs cameras and 2D data)
  double reprojection_sigma_px = 8.0;
  // The 3D term's factor for a keypoint whose detections in two or more views
  // are in the 2D term: those carry most of its data, each view with its own
  // confidence and robust weight, while the triangulated point has one isotropic
  // weight from the views' mean confidence and a gross error in a kept view
  // smeared into it. A keypoint without 2D data keeps the whole 3D weight. 1: the 3D
  // term at full weight everywhere (before 2026-12-18, with reprojection 0.1).
  // With the Human3.6M-like rig's ~3 mm per px, 3 per px^2 and view over four
  // views is about the 1 per mm^2 the 3D term had (docs/fitting.md).
  double keypoints_with_2d = 0.3;
  // How the Cauchy losses are minimized: > 0, that many rounds of least squares
  // with each observation's weight rho'(residual^2) fixed at the round's start
  // (iteratively reweighted least squares: Gauss-Newton then converges in a few
  // steps); 0, the losses themselves inside the solver (more, slower steps).
  int irls_rounds = 3;

  // Smoothness: lambda * |d/dt|^2 and lambda * |d2/dt2|^2 of the joint rotations
  // (axis-angle, rad/s and rad/s^2) and of the translation (mm/s, mm/s^2).
  double pose_velocity = 0.0;
  double pose_acceleration = 1e-2;
  double trans_velocity = 0.0;
  double trans_acceleration = 1e-6;
  // Cuts: a per-frame fit whose root moves faster than cut_speed (m/s) or turns
  // faster than cut_turn (rad/s) from the previous fitted frame starts a new
  // shot (an edited take, a person re-identified elsewhere), and no smoothness
  // term spans it: smoothing across a jump bends the frames on both sides
  // (mvfit demo's three motions: 24 joints 21.1 mm refined vs 20.5 per frame).
  // Sprinting is ~10 m/s, a fast pirouette ~15 rad/s. 0: never cut.
  double cut_speed = 12.0;
  double cut_turn = 25.0;

  double shape_bound = 3.0;      // |beta_i| <= shape_bound
  bool refine_shape = true;      // false: hold the shape given to the take

  // Keypoint offsets learned with the shape (docs/fitting.md, "Keypoint
  // offsets"): each kind of offset point of the layout (hips, shoulders, neck)
  // gets a change of its offset, shared by the take, with a Gaussian prior of
  // offset_sigma_mm per frame with data and |change| <= offset_bound_mm per
  // axis. Motion makes them observable (a knee turns about the true hip joint,
  // wherever the detector marks the hip); they are held with the shape.
  bool learn_offsets = false;   // off: it helps bench_mocap, hurts Shelf (docs/fitting.md)
  double offset_sigma_mm = 5.0;  // bench_mocap --quick: 5 mm 8.0 / 10.7, 20 mm 8.2 / 11.7 (clean / noisy)
  double offset_bound_mm = 60.0;

  int max_iter = 3;              // Levenberg-Marquardt iterations per reweighting round (more did
                                 // not lower the error in bench_mocap / bench_take)
  int later_max_iter = 3;        // ... in the rounds after the first (at most max_iter). 4 rounds
                                 // of 3 + 1 + 1 + 1 steps were as accurate on bench_take's long
                                 // take and 1/3 cheaper, but 0.4 mm worse on bench_mocap's
                                 // 40-frame takes
  double tol = 1e-4;             // stop below this relative objective decrease
  int threads = 0;               // frame evaluation threads (0: hardware concurrency, at most 8)
  // Another factorization than the block-banded Cholesky (empty: that one),
  // e.g. CHOLMOD's for comparison in bench_take --cholmod (core/cholmod, which
  // libmvfit does not link: THIRD-PARTY.md). Called once per problem.
  std::function<std::unique_ptr<SpdFactor>()> factor;

  // Empty if valid, else what is wrong.
  std::string check() const;
};

}  // namespace mvfit::take
