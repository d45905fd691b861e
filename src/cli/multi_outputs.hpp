// The multi-person path's files that cover every person of a frame, written
// once each person's pipeline is done, frame after frame from the files those
// pipelines wrote (so nothing of the take is held): keypoints3d/ and smpl/ in
// EasyMocap's multi-person form, and the overlays with everyone drawn.
#pragma once

#include <vector>

#include "multi_track.hpp"
#include "output_dir.hpp"

namespace mvcli {

// keypoints3d/ and smpl/ with every person of each frame (a frame nobody was
// triangulated in gets an empty list); each person's own files under
// people/<id>/ get its id too. take_frames: the take's frame numbers.
void merge_easymocap(const std::vector<Person>& people, const std::vector<long>& take_frames, OutputDir& out);

// With --overlays: spools a fitted frame's body for draw_overlays (p.bodies,
// opened on the first call).
void keep_body(Person& p, const FrameResult& r);

// overlays/: every --overlays N-th frame anyone was fitted in, everyone fitted
// there drawn in the colour of its id (the bodies spooled by keep_body).
void draw_overlays(const std::vector<Person>& people, const FitArgs& a, const mvfit_rig* rig,
                   const mvfit_model* model, const mvfit_layout* layout, const Capture& streamed, OutputDir& out);

}  // namespace mvcli
