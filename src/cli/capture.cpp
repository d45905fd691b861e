// Reading --keypoints through mvfit/keypoints.h: camera folders matched to the
// calibration (overlays.cpp: match_folders), per-frame files matched across
// cameras by the frame number in their names, and one person per view chosen
// consistently across views (and tracked) unless --person N (multi.cpp tracks
// every person instead).
#include <mvfit/keypoints.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "overlays.hpp"
#include "pipeline.hpp"

namespace fs = std::filesystem;

namespace mvcli {

namespace {

// body(i) for i in [0, n) on every core, contiguous blocks; rethrows the
// first error.
void parallel_for(size_t n, const std::function<void(size_t)>& body) {
  const size_t T = std::max<size_t>(1, std::min<size_t>(std::thread::hardware_concurrency(), n / 16 + 1));
  std::exception_ptr error;
  std::mutex m;
  std::vector<std::thread> ts;
  for (size_t t = 0; t < T; ++t)
    ts.emplace_back([&, t] {
      try {
        for (size_t i = t * n / T; i < (t + 1) * n / T; ++i) body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    });
  for (auto& th : ts) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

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

SequencePtr open_keypoints(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout, Capture& cap) {
  match_keypoint_folders(in, rig, layout, cap);
  std::vector<const char*> cdirs;
  for (const auto& d : cap.folders) cdirs.push_back(d.c_str());
  mvfit_keypoint_read_options ro = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  ro.layout = layout;
  mvfit_keypoint_sequence* sp = nullptr;
  check_read(mvfit_keypoint_sequence_read(&sp, cdirs.data(), cdirs.size(), &ro), in, cap);
  return SequencePtr(sp);
}

Capture select_person(const InputArgs& in, const mvfit_keypoint_sequence* seq, const mvfit_rig* rig, Capture cap) {
  const size_t V = cap.cameras.size(), K = static_cast<size_t>(cap.num_keypoints);
  long lo, hi;
  parse_range(in.frames, lo, hi);
  size_t F = 0;
  check(mvfit_keypoint_sequence_num_frames(&F, seq), kInternal, "keypoints");
  std::vector<size_t> frames;  // sequence frames in --frames
  for (size_t f = 0; f < F; ++f) {
    int64_t number = 0;
    check(mvfit_keypoint_sequence_frame_number(&number, seq, f), kInternal, "keypoints");
    if (number < lo || (hi >= 0 && number >= hi)) continue;
    frames.push_back(f);
    cap.frame_numbers.push_back(static_cast<long>(number));
  }
  const size_t n = frames.size();
  cap.kp2d.assign(n, std::vector<double>(V * K * 3, 0.0));
  mvfit_select_options so = MVFIT_SELECT_OPTIONS_INIT;
  so.triangulation.min_confidence = in.min_confidence;
  const bool consistent = in.person == "auto" || in.person == "all";
  bool crowded = false;  // a view with several people somewhere
  for (size_t f = 0; f < F && !crowded; ++f)
    for (size_t v = 0; v < V && !crowded; ++v) {
      uint32_t people = 0;
      check(mvfit_keypoint_sequence_num_people(&people, seq, f, v), kInternal, "keypoints");
      crowded = people > 1;
    }
  if (consistent && !crowded) {
    // One person at most per view: tracking has nobody to choose between, so
    // each frame's cross-view check stands alone and the frames run on every core.
    parallel_for(n, [&](size_t i) {
      check(mvfit_keypoint_sequence_select_frame(cap.kp2d[i].data(), cap.kp2d[i].size(), nullptr, nullptr, seq,
                                                 frames[i], rig, &so),
            kInternal, "person selection");
    });
  } else {
    std::vector<int32_t> choice(F * V, -1);
    if (consistent) {
      check(mvfit_keypoint_sequence_select_all(choice.data(), choice.size(), nullptr, seq, rig, &so), kInternal,
            "person selection");
    } else {
      const uint32_t want = static_cast<uint32_t>(std::stoul(in.person));
      for (size_t f = 0; f < F; ++f)
        for (size_t v = 0; v < V; ++v) {
          uint32_t people = 0;
          check(mvfit_keypoint_sequence_num_people(&people, seq, f, v), kInternal, "keypoints");
          choice[f * V + v] = want < people ? static_cast<int32_t>(want) : -1;
        }
    }
    for (size_t i = 0; i < n; ++i)
      check(mvfit_keypoint_sequence_frame(cap.kp2d[i].data(), cap.kp2d[i].size(), seq, frames[i],
                                          &choice[frames[i] * V]),
            kInternal, "keypoints frame");
  }
  if (cap.frame_numbers.empty())
    die(kInput, "--keypoints " + in.keypoints + ": no frames" + (in.frames.empty() ? "" : " in --frames " + in.frames));
  return cap;
}

}  // namespace mvcli
