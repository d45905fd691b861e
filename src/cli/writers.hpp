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
// What EasyMocap calls the model (its body_model: "smpl", "smplh", "smplx"; ""
// for another skeleton) and how many expression values its files carry.
struct EasyMocapBody {
  std::string type;
  int expression = 0;
};
// By the model's joints: 24 (SMPL), 52 with left_index1 at 22 (SMPL-H), 55 with
// jaw at 22 (SMPL-X).
EasyMocapBody easymocap_body(const mvfit_model* model);
// EasyMocap's smpl/%06d.json: [{id, Rh, Th, poses, shapes(, expression)}],
// poses[:3] = 0. poses: the full 3J axis-angle pose in the model's joint order
// (72 for SMPL; 156 for SMPL-H and 165 for SMPL-X, the lengths EasyMocap takes
// as full hand poses rather than PCA coefficients); SMPL-X adds 10 expression
// values (the face stage's, zeros where none was fitted). docs/formats.md.
void write_easymocap_smpl(const std::string& path, const FrameResult& r, const EasyMocapBody& body);
// mvfit's own per-frame JSON: every parameter, 3D keypoints, diagnostics.
// offsets: the --offsets file applied to joints and model_keypoints ("" if none).
void write_mvfit_frame(const std::string& path, const FrameResult& r, const Capture& cap,
                       const mvfit_layout* layout, bool fit, const std::string& offsets);
void write_summary_json(const std::string& path, const Summary& s, const Capture& cap,
                        const mvfit_layout* layout, const std::string& model_name, bool fit,
                        const std::string& offsets);

}  // namespace mvcli
