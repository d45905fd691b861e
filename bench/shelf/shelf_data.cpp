#include "shelf_data.hpp"

#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace shelf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinConf = 0.1;       // detections compared with the truth
constexpr int kMinMatched = 4;         // keypoints a comparison needs
constexpr double kAcceptTorso = 0.25;  // accept: median distance <= this x projected torso length

// Median pixel distance between a detection's 12 limb keypoints and the
// projected truth (NaN if fewer than kMinMatched comparable keypoints).
double match_px(const double* det, const std::vector<double>& proj) {
  std::vector<double> d;
  for (int s = 0; s < 12; ++s) {
    const double* k = det + 3 * kBody25OfShelf[s];
    if (!(k[2] >= kMinConf) || !std::isfinite(proj[2 * s])) continue;
    d.push_back(std::hypot(k[0] - proj[2 * s], k[1] - proj[2 * s + 1]));
  }
  return static_cast<int>(d.size()) >= kMinMatched ? median(d) : kNaN;
}

}  // namespace

ShelfData load_shelf(const std::string& dir, long max_frames) {
  ShelfData s;
  mvfit_rig* rig = nullptr;
  check(mvfit_rig_load(&rig, (dir + "/calibration.toml").c_str()), dir + "/calibration.toml");
  s.rig.reset(rig);
  check(mvfit_rig_camera_count(&s.views, rig), "rig");
  mvfit_layout* layout = nullptr;
  check(mvfit_layout_builtin(&layout, "BODY_25"), "layout");
  s.layout.reset(layout);
  mvfit_keypoint_read_options ro = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  ro.layout = layout;
  mvfit_keypoint_sequence* seq = nullptr;
  check(mvfit_keypoint_sequence_read_root(&seq, (dir + "/keypoints").c_str(), &ro), dir + "/keypoints");
  Sequence seqh(seq);
  size_t nv = 0, nf = 0;
  check(mvfit_keypoint_sequence_num_views(&nv, seq), "views");
  check(mvfit_keypoint_sequence_num_frames(&nf, seq), "frames");
  if (nv != s.views) throw std::runtime_error(dir + ": " + std::to_string(nv) + " keypoint folders, " +
                                              std::to_string(s.views) + " cameras");
  for (size_t v = 0; v < nv; ++v) {  // cam_01.. folders must line up with the calibration's cameras
    const char* name = nullptr;
    mvfit_camera_desc cam;
    check(mvfit_keypoint_sequence_camera_name(&name, seq, v), "camera name");
    check(mvfit_rig_camera(&cam, rig, v), "camera");
    if (std::string(name) != cam.name)
      throw std::runtime_error(dir + ": keypoint folder " + name + " is not camera " + cam.name);
  }

  mvfit_truth* truth = nullptr;
  check(mvfit_truth_load(&truth, (dir + "/ground_truth.json").c_str(), nullptr), dir + "/ground_truth.json");
  Truth th(truth);
  size_t nj = 0, np = 0;
  check(mvfit_truth_num_joints(&nj, truth), "truth");
  check(mvfit_truth_num_people(&np, truth), "truth");
  if (nj != kShelfJoints) throw std::runtime_error("ground truth: " + std::to_string(nj) + " joints, expected 15");
  for (size_t j = 0; j < nj; ++j) {
    const char* n = nullptr;
    check(mvfit_truth_joint_name(&n, truth, j), "truth joint");
    s.truth_joints.emplace_back(n);
  }
  for (size_t p = 0; p < np; ++p) {
    const char* id = nullptr;
    check(mvfit_truth_person_id(&id, truth, p), "truth person");
    s.actors.emplace_back(id);
  }
  std::sort(s.actors.begin(), s.actors.end());

  const size_t F = std::min(nf, static_cast<size_t>(std::max(1L, max_frames)));
  const size_t A = s.actors.size(), V = s.views;
  s.kp2d.assign(A, std::vector<std::vector<double>>(F));
  s.gt.assign(A, std::vector<std::vector<double>>(F));
  s.all_kp.resize(F);
  s.all_counts.resize(F);
  std::vector<double> person(25 * 3), proj(2 * 15);
  for (size_t f = 0; f < F; ++f) {
    int64_t number = 0;
    check(mvfit_keypoint_sequence_frame_number(&number, seq, f), "frame number");
    s.frames.push_back(static_cast<long>(number));
    std::vector<bool> present(A);
    for (size_t a = 0; a < A; ++a) {
      s.gt[a][f].assign(3 * kShelfJoints, kNaN);
      size_t n = 0;
      check(mvfit_truth_points(s.gt[a][f].data(), kShelfJoints, &n, truth, number, s.actors[a].c_str()), "truth");
      present[a] = std::isfinite(s.gt[a][f][0]);
      if (present[a]) {
        s.oracle.actor_frames++;
        s.oracle.view_slots += static_cast<long>(V);
        s.kp2d[a][f].assign(V * 25 * 3, 0.0);
      }
    }
    std::vector<int> views_of(A, 0);
    for (size_t v = 0; v < V; ++v) {
      uint32_t people = 0;
      check(mvfit_keypoint_sequence_num_people(&people, seq, f, v), "people");
      std::vector<std::vector<double>> dets(people, std::vector<double>(75));
      for (uint32_t p = 0; p < people; ++p) {
        check(mvfit_keypoint_sequence_person(dets[p].data(), 75, seq, f, v, p), "person");
        s.all_kp[f].insert(s.all_kp[f].end(), dets[p].begin(), dets[p].end());
      }
      s.all_counts[f].push_back(people);
      // Every (score, actor, detection) that passes; greedy one-to-one from the best.
      std::vector<std::tuple<double, size_t, uint32_t>> cand;
      std::vector<bool> had_any(A);
      for (size_t a = 0; a < A; ++a) {
        if (!present[a]) continue;
        check(mvfit_rig_project(proj.data(), nullptr, rig, v, s.gt[a][f].data(), kShelfJoints), "project");
        const double torso = std::hypot(proj[2 * 12] - proj[2 * 14], proj[2 * 12 + 1] - proj[2 * 14 + 1]);
        const double accept = std::max(10.0, kAcceptTorso * torso);
        for (uint32_t p = 0; p < people; ++p) {
          const double d = match_px(dets[p].data(), proj);
          if (!std::isfinite(d)) continue;
          had_any[a] = true;
          if (d <= accept) cand.emplace_back(d, a, p);
        }
      }
      std::sort(cand.begin(), cand.end());
      std::vector<bool> actor_done(A), det_used(people);
      for (const auto& [d, a, p] : cand) {
        if (actor_done[a] || det_used[p]) continue;
        actor_done[a] = det_used[p] = true;
        std::copy(dets[p].begin(), dets[p].end(), s.kp2d[a][f].begin() + static_cast<long>(v * 75));
        s.oracle.assigned++;
        s.oracle.match_px.push_back(d);
        views_of[a]++;
      }
      for (size_t a = 0; a < A; ++a)
        if (present[a] && had_any[a] && !actor_done[a]) s.oracle.rejected++;
    }
    for (size_t a = 0; a < A; ++a)
      if (present[a] && views_of[a] < 2) {
        s.oracle.too_few_views++;
        s.kp2d[a][f].clear();
      }
  }
  return s;
}

}  // namespace shelf
