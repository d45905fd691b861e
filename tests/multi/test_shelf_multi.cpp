// Shelf (../shared/data/shelf, real OpenPose detections of up to four people
// in five views, 3D ground truth for actors 0-3) through mvfit_tracker with
// association and tracking only: every annotated actor found in every frame
// (its tracked person's limb joints within 0.3 m on average), no identity
// switch, and the triangulated limbs as accurate as bench_shelf reports.
// Skips when ../shared is absent.
#include <mvfit/mvfit.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

namespace {

// BODY_25 keypoint of each of Shelf's 12 limb joints (ground_truth.json order).
constexpr int kBody25OfShelf[12] = {11, 10, 9, 12, 13, 14, 4, 3, 2, 5, 6, 7};
// The 8 arm and leg limbs as pairs of those joints.
constexpr int kLimbs[8][2] = {{0, 1}, {1, 2}, {3, 4}, {4, 5}, {6, 7}, {7, 8}, {9, 10}, {10, 11}};

void ok(int rc) {
  if (rc != MVFIT_OK) fail_msg("%s: %s", mvfit_error_code_name(rc), mvfit_error_last()->message);
}

double dist(const double* a, const double* b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

}  // namespace

static void test_shelf_tracking(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("shelf/ground_truth.json");
  const std::string dir = std::string(MVFIT_SHARED_DATA) + "/shelf";
  mvfit_rig* rig = nullptr;
  mvfit_layout* layout = nullptr;
  mvfit_keypoint_sequence* seq = nullptr;
  mvfit_truth* truth = nullptr;
  mvfit_tracker* t = nullptr;
  ok(mvfit_rig_load(&rig, (dir + "/calibration.toml").c_str()));
  ok(mvfit_layout_builtin(&layout, "BODY_25"));
  mvfit_keypoint_read_options ro = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  ro.layout = layout;
  ok(mvfit_keypoint_sequence_read_root(&seq, (dir + "/keypoints").c_str(), &ro));
  ok(mvfit_truth_load(&truth, (dir + "/ground_truth.json").c_str(), nullptr));
  mvfit_tracker_options to = MVFIT_TRACKER_OPTIONS_INIT;
  to.fit = 0;
  to.num_keypoints = 25;
  to.fps = 25;
  ok(mvfit_tracker_new(&t, rig, nullptr, &to));
  size_t V = 0, F = 0, A = 0, n = 0;
  ok(mvfit_keypoint_sequence_num_views(&V, seq));
  ok(mvfit_keypoint_sequence_num_frames(&F, seq));
  ok(mvfit_truth_num_people(&A, truth));
  std::vector<std::string> actors;
  for (size_t a = 0; a < A; ++a) {
    const char* id = nullptr;
    ok(mvfit_truth_person_id(&id, truth, a));
    actors.emplace_back(id);
  }
  std::map<std::string, long> frames, found, limbs, limbs_ok, switches;
  std::map<std::string, int> last;
  for (size_t f = 0; f < F; ++f) {
    std::vector<double> kp;
    std::vector<size_t> counts(V);
    for (size_t v = 0; v < V; ++v) {
      uint32_t np = 0;
      ok(mvfit_keypoint_sequence_num_people(&np, seq, f, v));
      counts[v] = np;
      for (uint32_t p = 0; p < np; ++p) {
        std::vector<double> b(75);
        ok(mvfit_keypoint_sequence_person(b.data(), 75, seq, f, v, p));
        kp.insert(kp.end(), b.begin(), b.end());
      }
    }
    ok(mvfit_tracker_add_frame(nullptr, t, kp.data(), counts.data(), V, 25));
    int64_t number = 0;
    ok(mvfit_keypoint_sequence_frame_number(&number, seq, f));
    ok(mvfit_tracker_observed(nullptr, 0, &n, t));
    std::vector<int32_t> ids(n);
    ok(mvfit_tracker_observed(ids.data(), n, &n, t));
    for (const std::string& actor : actors) {
      double gt[45];
      ok(mvfit_truth_points(gt, 15, &n, truth, number, actor.c_str()));
      if (!std::isfinite(gt[0])) continue;
      if (f < 2) continue;  // no track is confirmed before its third frame
      frames[actor]++;
      // The tracked person nearest the actor (mean over the 12 limb joints).
      double best = INFINITY, bp[36];
      int bid = -1;
      for (int32_t id : ids) {
        double pts[75], s = 0;
        int m = 0;
        ok(mvfit_tracker_track_points(pts, nullptr, 25, &n, t, id, f));
        double q[36];
        for (int j = 0; j < 12; ++j) {
          for (int c = 0; c < 3; ++c) q[3 * j + c] = pts[3 * kBody25OfShelf[j] + c];
          if (std::isfinite(q[3 * j])) s += dist(q + 3 * j, gt + 3 * j), ++m;
        }
        if (m >= 6 && s / m < best) {
          best = s / m, bid = id;
          for (int i = 0; i < 36; ++i) bp[i] = q[i];
        }
      }
      if (bid < 0 || !(best < 0.3)) continue;
      found[actor]++;
      if (last.count(actor) && last[actor] != bid) switches[actor]++;
      last[actor] = bid;
      for (const auto& l : kLimbs) {
        limbs[actor]++;
        const double *a = bp + 3 * l[0], *b = bp + 3 * l[1], *ga = gt + 3 * l[0], *gb = gt + 3 * l[1];
        if (std::isfinite(a[0]) && std::isfinite(b[0]) && (dist(a, ga) + dist(b, gb)) / 2 <= 0.5 * dist(ga, gb))
          limbs_ok[actor]++;
      }
    }
  }
  for (const std::string& a : actors) {
    const double pcp = 100.0 * limbs_ok[a] / limbs[a];
    std::printf("actor %s: %ld / %ld frames found, %ld switches, arm and leg PCP (triangulation) %.1f\n", a.c_str(),
                found[a], frames[a], switches[a], pcp);
    assert_int_equal(found[a], frames[a]);
    assert_int_equal(switches[a], 0);
    // Measured: 99.2, 88.2, 98.2, 87.9 (the detections' own limbs; fitting adds the rest).
    assert_true(pcp >= (a == "1" || a == "3" ? 86.0 : 97.0));
  }
  mvfit_tracker_free(t);
  mvfit_truth_free(truth);
  mvfit_keypoint_sequence_free(seq);
  mvfit_layout_free(layout);
  mvfit_rig_free(rig);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_shelf_tracking)};
  return mvfit_test_exit(cmocka_run_group_tests(tests, nullptr, nullptr));
}
