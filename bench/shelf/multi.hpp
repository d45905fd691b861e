// Shelf with every actor at once (issue 14): all detections as shipped go
// through the multi-person tracker (mvfit/multi.h: association across views,
// tracking, one body per track), no oracle. Scored as the field does: for
// each annotated actor in a frame, the prediction nearest to it (13-joint
// mean error) among the tracks observed there; identity switches: changes of
// the id matched to an actor between the frames it was matched (within 0.5 m).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "evaluate.hpp"

namespace shelf {

struct MultiOptions {
  std::string name;
  bool fit = true;      // false: association, triangulation and tracking only
  bool refine = true;   // each track's take refined at the end
  double fps = 25;      // Shelf: 25 frames/s
  bool certify = true;  // MVFIT_PARAM_EXP_PRESOLVE_CERTIFY (0: Ipopt after every pre-solve)
};

// Where the per-frame fits' time goes (mvfit_fit_result_summary of each).
struct FitStats {
  long fits = 0, warm = 0, stage1_ran = 0;
  long stage1_it = 0, stage2_it = 0, presolve1_it = 0, presolve2_it = 0;
  long stage1_ipopt = 0, stage2_ipopt = 0;  // stages Ipopt ran in (not certified after the pre-solve)
  double stage1_s = 0, stage2_s = 0, total_s = 0;  // Ipopt's solves and whole fits (wall clock)
  double mpjpe_sum = 0;                            // metres
};

struct MultiRun {
  std::map<int, ActorRun> tracks;  // by id; frames aligned with ShelfData::frames, ran = observed
  double cpu_seconds = 0;          // mvfit_tracker_add_frame over the take, one thread (CPU time)
  double refine_cpu_seconds = 0;   // the refinements, all their threads (CPU time)
  double association_seconds = 0, tracking_seconds = 0, fit_seconds = 0;  // the frame summaries' (wall clock)
  long people = 0, detections = 0, frames = 0;
  FitStats fits;                   // the per-frame fits' diagnostics (results not refined)
};

MultiRun run_multi(const ShelfData& d, const mvfit_model* model, const MultiOptions& o);

struct MultiScore {
  ActorScore score;
  int switches = 0;
  long matched = 0;  // annotated frames with a prediction within 0.5 m
};

MultiScore score_multi(const ShelfData& d, size_t actor, const MultiRun& r, const Predictor& p);

}  // namespace shelf
