// Output files of a run (docs/formats.md).
#pragma once

#include <string>
#include <vector>

#include "body.hpp"
#include "pipeline.hpp"

namespace mvcli {

std::string frame_name(long frame);  // "%06ld"

// EasyMocap's keypoints3d/%06d.json: [{id, keypoints3d: [[x, y, z, c], ...]}].
void write_easymocap_keypoints3d(const std::string& path, const FrameResult& r);
// EasyMocap's smpl/%06d.json: [{id, Rh, Th, poses, shapes}], poses[:3] = 0.
void write_easymocap_smpl(const std::string& path, const FrameResult& r);
// mvfit's own per-frame JSON: every parameter, 3D keypoints, diagnostics.
// offsets: the --offsets file applied to joints and model_keypoints ("" if none).
void write_mvfit_frame(const std::string& path, const FrameResult& r, const Capture& cap,
                       const mvfit_layout* layout, bool fit, const std::string& offsets);
void write_summary_json(const std::string& path, const Summary& s, const Capture& cap,
                        const mvfit_layout* layout, const std::string& model_name, bool fit,
                        const std::string& offsets);

}  // namespace mvcli
