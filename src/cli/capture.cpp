// Reading --keypoints through mvfit/keypoints.h: camera folders matched to the
// calibration (overlays.cpp: match_folders) and reading errors in the user's
// words. The frames themselves are read as the pipeline goes (frame_source.hpp)
// or, for several people, whole (multi.cpp).
#include <mvfit/keypoints.h>

#include <filesystem>

#include "overlays.hpp"
#include "pipeline.hpp"

namespace fs = std::filesystem;

namespace mvcli {

void SequenceFree::operator()(mvfit_keypoint_sequence* s) const { mvfit_keypoint_sequence_free(s); }

void match_keypoint_folders(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout, Capture& cap) {
  size_t V = 0;
  check(mvfit_rig_camera_count(&V, rig), kInternal, "rig");
  for (size_t v = 0; v < V; ++v) {
    mvfit_camera_desc d;
    check(mvfit_rig_camera(&d, rig, v), kInternal, "rig");
    cap.cameras.push_back(d.name);
  }
  uint32_t K = 0;
  check(mvfit_layout_num_keypoints(&K, layout), kInternal, "layout");
  cap.num_keypoints = static_cast<int>(K);
  cap.layout_name = mvfit_layout_name(layout);

  std::error_code ec;
  if (!fs::exists(in.keypoints, ec)) die(kInput, "--keypoints " + in.keypoints + ": no such folder");
  if (!fs::is_directory(in.keypoints, ec)) die(kInput, "--keypoints " + in.keypoints + ": not a folder");
  std::vector<std::string> dirs;
  for (const auto& e : fs::directory_iterator(in.keypoints, ec)) {
    if (!e.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(e.path(), ec))
      if (f.path().extension() == ".json") {
        dirs.push_back(e.path().string());
        break;
      }
  }
  if (dirs.empty()) die(kInput, "--keypoints " + in.keypoints + ": no camera sub-folders with .json files");
  cap.folders = match_folders(cap.cameras, dirs, "--keypoints", in.keypoints, &cap.matched_by);
}

void check_read(int rc, const InputArgs& in, const Capture& cap) {
  if (rc == MVFIT_ESHAPE)
    check(rc, kInput, "--keypoints " + in.keypoints + " (wrong --layout? " + cap.layout_name + " has " +
                          std::to_string(cap.num_keypoints) + " keypoints)");
  check(rc, kInput, "--keypoints " + in.keypoints);
}

}  // namespace mvcli
