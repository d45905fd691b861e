// Tracking with stable ids (src/core/multi/tracker.hpp) on synthetic scenes
// through the association: two people crossing, people entering, leaving and
// coming back, a person unseen for a few frames, and hundreds of false
// detections per view (their ghosts never become tracks).
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

#include "core/multi/associate.hpp"
#include "core/multi/tracker.hpp"
#include "scene.hpp"
#include "triangulate/synth.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using namespace mvfit::multi;

namespace {

struct Ids {
  std::map<int, std::vector<int>> per_actor;  // actor -> its confirmed track id per frame (-1: none)
  std::set<int> confirmed;                    // every id given
  int switches(int actor) const {             // id changes between frames the actor had one
    int s = 0, last = -1;
    for (int id : per_actor.at(actor)) {
      if (id < 0) continue;
      if (last >= 0 && id != last) ++s;
      last = id;
    }
    return s;
  }
  int frames_with(int actor) const {
    int n = 0;
    for (int id : per_actor.at(actor)) n += id >= 0;
    return n;
  }
};

Ids run(const Rig& rig, std::vector<scene::Actor> actors, const scene::Options& so, int frames, unsigned seed,
        const TrackOptions& to = {}) {
  const size_t A = actors.size();
  scene::Generator gen(rig, std::move(actors), so, seed);
  Associator assoc(rig);
  Tracker tracker(scene::kK, to);
  Ids ids;
  for (size_t a = 0; a < A; ++a) ids.per_actor[static_cast<int>(a)].assign(static_cast<size_t>(frames), -1);
  for (int f = 0; f < frames; ++f) {
    const scene::Frame fr = gen.make(f);
    const Frame2D in = Frame2D::from_counts(fr.keypoints.data(), fr.counts.data(), fr.counts.size(), scene::kK);
    std::vector<int> owner;
    const std::vector<Person> people = assoc.run(in, &owner);
    std::vector<const std::vector<TriPoint>*> pts;
    std::vector<int> views;
    for (const Person& p : people) pts.push_back(&p.points), views.push_back(p.views);
    const std::vector<int> uid = tracker.update(pts, views, f);
    for (const Track& t : tracker.tracks())
      if (t.confirmed()) ids.confirmed.insert(t.id);
    // Each person's actor: the majority of its detections.
    for (size_t i = 0; i < people.size(); ++i) {
      std::map<int, int> votes;
      for (size_t d = 0; d < owner.size(); ++d)
        if (owner[d] == static_cast<int>(i)) votes[fr.truth[d]]++;
      int actor = -1, n = 0;
      for (auto [a, c] : votes)
        if (c > n) actor = a, n = c;
      const Track* t = tracker.find(uid[i]);
      if (actor >= 0 && t && t->confirmed()) ids.per_actor[actor][static_cast<size_t>(f)] = t->id;
    }
  }
  return ids;
}

// An actor absent from frames [from, to) of another actor's path.
scene::Actor with_gap(scene::Actor a, int from, int to) {
  auto path = a.path;
  a.path = [=](int f, Eigen::Vector2d* p, double* h) { return (f < from || f >= to) && path(f, p, h); };
  return a;
}

}  // namespace

// Two people walk towards each other on lines 0.5 m apart and pass: each keeps
// its id through the crossing (in several views one hides the other).
static void test_crossing(void**) {
  const Rig rig = synth::ring(5, 5.0);
  const int F = 90;
  const Ids ids = run(rig, {scene::line({-2, 0.25}, {2, 0.25}, 0, F), scene::line({2, -0.25}, {-2, -0.25}, 0, F)}, {},
                      F, 11);
  std::printf("crossing: ids %zu, frames with an id %d / %d, switches %d / %d\n", ids.confirmed.size(),
              ids.frames_with(0), ids.frames_with(1), ids.switches(0), ids.switches(1));
  assert_int_equal(ids.confirmed.size(), 2);
  assert_int_equal(ids.switches(0), 0);
  assert_int_equal(ids.switches(1), 0);
  // Confirmed after min_hits (3) frames; every later frame keeps its id.
  assert_true(ids.frames_with(0) >= F - 2 && ids.frames_with(1) >= F - 2);
  assert_true(ids.per_actor.at(0)[F - 1] != ids.per_actor.at(1)[F - 1]);
}

// A third person enters at frame 20 and leaves at 50, and comes back at 80 (a
// new id: the old track ended after its grace period); another is unseen by
// every camera for frames 30-35 (within the grace period: same id).
static void test_enter_leave_unseen(void**) {
  const Rig rig = synth::ring(5, 5.0);
  const int F = 110;
  scene::Actor walker = scene::circle({0, 0}, 1.5, 0.0, 0.03);
  scene::Actor hidden = with_gap(scene::circle({0.3, -0.2}, 0.8, 2.0, -0.05), 30, 36);
  scene::Actor visitor = with_gap(scene::line({-1.8, 1.5}, {1.8, -1.5}, 20, 110), 50, 80);
  TrackOptions to;
  to.max_missed = 15;
  const Ids ids = run(rig, {walker, hidden, visitor}, {}, F, 12, to);
  std::printf("enter/leave: ids %zu, switches %d %d %d\n", ids.confirmed.size(), ids.switches(0), ids.switches(1),
              ids.switches(2));
  assert_int_equal(ids.switches(0), 0);
  assert_int_equal(ids.switches(1), 0);       // unseen for 6 frames, same id
  assert_int_equal(ids.switches(2), 1);       // left for 30 frames: a new id on return
  assert_int_equal(ids.confirmed.size(), 4);  // walker, hidden, visitor twice
  const auto& v = ids.per_actor.at(2);
  assert_int_equal(v[19], -1);
  assert_int_equal(v[21], -1);  // confirmed at its third frame (22)
  assert_true(v[22] >= 0 && v[49] == v[22]);
  assert_true(v[82] >= 0 && v[82] != v[22]);
  for (int f = 30; f < 36; ++f) assert_int_equal(ids.per_actor.at(1)[static_cast<size_t>(f)], -1);
  assert_int_equal(ids.per_actor.at(1)[36], ids.per_actor.at(1)[29]);
}

// 200 person-shaped false detections per view around three walkers: the
// association's ghosts never last three frames, so only the three walkers get
// ids.
static void test_false_detections_no_ghost_tracks(void**) {
  const Rig rig = synth::ring(5, 5.0);
  scene::Options so;
  so.false_per_view = 200;
  const Ids ids = run(rig,
                      {scene::circle({0, 0}, 1.5, 0.0, 0.03), scene::circle({0.3, -0.2}, 0.8, 2.0, -0.05),
                       scene::circle({-0.5, 0.6}, 2.2, 4.0, 0.02)},
                      so, 30, 13);
  std::printf("200 false per view: ids %zu\n", ids.confirmed.size());
  assert_int_equal(ids.confirmed.size(), 3);
  for (int a = 0; a < 3; ++a) {
    assert_int_equal(ids.switches(a), 0);
    assert_int_equal(ids.frames_with(a), 28);
  }
}

// max_people: a fourth person never gets an id while three are tracked.
static void test_max_people(void**) {
  const Rig rig = synth::ring(5, 5.0);
  TrackOptions to;
  to.max_people = 2;
  const Ids ids = run(rig,
                      {scene::circle({0, 0}, 1.5, 0.0, 0.03), scene::circle({0.3, -0.2}, 0.8, 2.0, -0.05),
                       with_gap(scene::circle({-0.5, 0.6}, 2.2, 4.0, 0.02), 0, 5)},
                      {}, 20, 14, to);
  assert_int_equal(ids.confirmed.size(), 2);
  assert_int_equal(ids.frames_with(2), 0);  // came last
}

static void test_bad_calls(void**) {
  Tracker t(3);
  std::vector<TriPoint> p(3), q(4);
  for (TriPoint& x : p) x.status = TriStatus::ok, x.X = Eigen::Vector3d(1, 2, 3);
  assert_int_equal(t.update({&p}, {}, 0).size(), 1);
  auto code = [&](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.code();
    }
    return Errc::ok;
  };
  assert_true(code([&] { t.update({&p}, {}, 0); }) == Errc::inval);    // frame not after the last
  assert_true(code([&] { t.update({&q}, {}, 1); }) == Errc::shape);    // 4 keypoints for 3
  assert_true(code([&] { t.update({nullptr}, {}, 2); }) == Errc::shape);
  assert_true(code([] { Tracker(0); }) == Errc::inval);
  TrackOptions o;
  o.gate_m = std::nan("");
  assert_true(code([&] { Tracker(3, o); }) == Errc::inval);
  // An empty frame: live tracks miss, a tentative one is dropped.
  assert_true(code([&] { t.update({&p}, {2, 2}, 3); }) == Errc::shape);  // 2 view counts for 1 person
  assert_true(t.update({}, {}, 5).empty());
  assert_true(t.tracks().empty());
  assert_int_equal(t.ended().size(), 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crossing),
      cmocka_unit_test(test_enter_leave_unseen),
      cmocka_unit_test(test_false_detections_no_ghost_tracks),
      cmocka_unit_test(test_max_people),
      cmocka_unit_test(test_bad_calls),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
