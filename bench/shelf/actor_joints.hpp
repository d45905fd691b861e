// Per joint and per actor: where each body's fit loses against Shelf's
// annotation (docs/BENCHMARKS.md, "The default body": comparing two bodies on
// actors other than the one the layout was tuned on).
#pragma once

#include <string>
#include <vector>

#include "evaluate.hpp"

namespace shelf {

// Markdown: the mean error of each of the 13 joints of the mean (Shelf's pelvis
// rule: `mid` is the map `shelf` predictor) per actor, actor 0 on `held` frames
// and the others on all; then the mean offset fitted − truth of each joint in the
// annotated person's frame (x left, y up, z forward), per actor. runs: one per actor.
std::string per_actor_joint_tables(const ShelfData& d, const std::vector<ActorRun>& runs, const Predictor& mid,
                                   const FrameFilter& held, const std::string& held_name);

}  // namespace shelf
