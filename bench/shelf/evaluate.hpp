// Runs the variants on every actor and turns what each reports into Shelf's
// 15 joints (docs/BENCHMARKS.md, "Shelf (real detections)", says which point
// stands for which joint).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "metrics.hpp"
#include "pipeline.hpp"
#include "shelf_data.hpp"

namespace shelf {

// One variant on one actor: the pipeline's output per frame (aligned with
// ShelfData::frames; frames where the actor has no detections stay empty).
struct ActorRun {
  std::vector<FrameOut> frames;
  std::vector<bool> ran;
};

ActorRun run_actor(const ShelfData& d, const mvfit_model* model, size_t actor, const PipelineOptions& o);

// Shelf's 15 joints from what a frame reports (empty vector: no prediction).
using Predictor = std::function<std::vector<double>(const FrameOut&)>;

// Triangulated BODY_25 keypoints mapped directly: the 12 limb joints, the
// pelvis = MidHip (or the midpoint of the hips), the bottom and top of the head
// from nose, ears and shoulders by VoxelPose's coco2shelf3D rule.
Predictor triangulation_predictor(bool pelvis_midpoint);
// A fitted frame's reported points through a joint map (built-in name), after
// the offsets if given; head_rule: the bottom and top of the head from the
// fitted BODY_25 keypoints by VoxelPose's rule instead (as for triangulation).
Predictor fit_predictor(const mvfit_model* model, const mvfit_layout* layout, const std::string& map,
                        const std::vector<std::string>& truth_joints, const mvfit_offsets* offsets = nullptr,
                        bool head_rule = false);

// Frames kept by a score: frame index -> bool.
using FrameFilter = std::function<bool(size_t)>;
ActorScore score(const ShelfData& d, size_t actor, const ActorRun& run, const Predictor& p, const FrameFilter& keep);

// A built-in joint map; the Shelf map restricted to the joints whose
// annotation differs from the model's by construction (hips, bottom and top of
// the head), for offsets that do not touch the limbs.
Map builtin_map(const std::string& name);
Map shelf_torso_map();

// Offsets learned from the frames `keep` selects of one run.
Offsets learn_offsets(const ShelfData& d, const mvfit_model* model, size_t actor, const ActorRun& run,
                      const mvfit_joint_map* map, const FrameFilter& keep, bool median, const std::string& note);

}  // namespace shelf
