// Reading --keypoints through mvfit/keypoints.h: camera folders matched to the
// calibration (overlays.cpp: match_folders), per-frame files matched across
// cameras by the frame number in their names, and one person per view chosen
// consistently across views (and tracked) unless --person N (multi.cpp tracks
// every person instead).
#include <mvfit/keypoints.h>

#include <filesystem>
#include <memory>

#include "overlays.hpp"
#include "pipeline.hpp"

namespace fs = std::filesystem;

namespace mvcli {

void SequenceFree::operator()(mvfit_keypoint_sequence* s) const { mvfit_keypoint_sequence_free(s); }

SequencePtr open_keypoints(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout, Capture& cap) {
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

  std::vector<const char*> cdirs;
  for (const auto& d : cap.folders) cdirs.push_back(d.c_str());
  mvfit_keypoint_read_options ro = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  ro.layout = layout;
  mvfit_keypoint_sequence* sp = nullptr;
  int rc = mvfit_keypoint_sequence_read(&sp, cdirs.data(), cdirs.size(), &ro);
  if (rc == MVFIT_ESHAPE)
    check(rc, kInput, "--keypoints " + in.keypoints + " (wrong --layout? " + mvfit_layout_name(layout) +
                          " has " + std::to_string(K) + " keypoints)");
  check(rc, kInput, "--keypoints " + in.keypoints);
  return SequencePtr(sp);
}

Capture read_capture(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout) {
  Capture cap;
  SequencePtr seq = open_keypoints(in, rig, layout, cap);
  return select_person(in, seq.get(), rig, std::move(cap));
}

Capture select_person(const InputArgs& in, const mvfit_keypoint_sequence* seq, const mvfit_rig* rig, Capture cap) {
  const size_t V = cap.cameras.size(), K = static_cast<size_t>(cap.num_keypoints);
  long lo, hi;
  parse_range(in.frames, lo, hi);
  size_t F = 0;
  check(mvfit_keypoint_sequence_num_frames(&F, seq), kInternal, "keypoints");
  std::vector<int32_t> choice(F * V, -1);
  if (in.person == "auto" || in.person == "all") {
    mvfit_select_options so = MVFIT_SELECT_OPTIONS_INIT;
    so.triangulation.min_confidence = in.min_confidence;
    check(mvfit_keypoint_sequence_select_all(choice.data(), choice.size(), nullptr, seq, rig, &so),
          kInternal, "person selection");
  } else {
    const uint32_t n = static_cast<uint32_t>(std::stoul(in.person));
    for (size_t f = 0; f < F; ++f)
      for (size_t v = 0; v < V; ++v) {
        uint32_t people = 0;
        check(mvfit_keypoint_sequence_num_people(&people, seq, f, v), kInternal, "keypoints");
        choice[f * V + v] = n < people ? static_cast<int32_t>(n) : -1;
      }
  }
  for (size_t f = 0; f < F; ++f) {
    int64_t number = 0;
    check(mvfit_keypoint_sequence_frame_number(&number, seq, f), kInternal, "keypoints");
    if (number < lo || (hi >= 0 && number >= hi)) continue;
    std::vector<double> kp(V * K * 3);
    check(mvfit_keypoint_sequence_frame(kp.data(), kp.size(), seq, f, &choice[f * V]), kInternal,
          "keypoints frame");
    cap.frame_numbers.push_back(static_cast<long>(number));
    cap.kp2d.push_back(std::move(kp));
  }
  if (cap.frame_numbers.empty())
    die(kInput, "--keypoints " + in.keypoints + ": no frames" + (in.frames.empty() ? "" : " in --frames " + in.frames));
  return cap;
}

}  // namespace mvcli
