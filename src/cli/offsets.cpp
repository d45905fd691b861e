#include "offsets.hpp"

#include <algorithm>

namespace mvcli {

OffsetsPtr load_offsets(const std::string& path, const mvfit_model* model, const mvfit_layout* layout) {
  mvfit_offsets* o = nullptr;
  check(mvfit_offsets_load(&o, path.c_str()), kInput, "--offsets " + path);
  OffsetsPtr p(o);
  // A trial run at the rest pose: a layout mismatch or an unknown keypoint
  // fails here, before any frame is fitted.
  uint32_t K = 0;
  check(mvfit_layout_num_keypoints(&K, layout), kInternal, "layout");
  const size_t J = static_cast<size_t>(mvfit_model_num_joints(model));
  std::vector<double> pose(3 * J, 0.0), pts(3 * (J + K), 0.0);
  check(mvfit_offsets_apply(pts.data(), pts.size() / 3, nullptr, o, model, layout, pose.data(), pts.data(),
                            pts.size() / 3),
        kInput, "--offsets " + path + " with --layout " + mvfit_layout_name(layout));
  return p;
}

void apply_offsets(const mvfit_offsets* offsets, const mvfit_model* model, const mvfit_layout* layout,
                   FrameResult& r) {
  std::vector<double> pts(r.joints);
  pts.insert(pts.end(), r.model_kp.begin(), r.model_kp.end());
  const size_t n = pts.size() / 3;
  check(mvfit_offsets_apply(pts.data(), n, nullptr, offsets, model, layout, r.params.pose.data(), pts.data(), n),
        kInternal, "offsets of frame " + std::to_string(r.frame));
  std::copy(pts.begin(), pts.begin() + static_cast<long>(r.joints.size()), r.joints.begin());
  std::copy(pts.begin() + static_cast<long>(r.joints.size()), pts.end(), r.model_kp.begin());
}

}  // namespace mvcli
