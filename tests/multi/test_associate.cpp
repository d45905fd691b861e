// Cross-view association (src/core/multi): multi-way matching, the Hungarian
// method, and whole frames of synthetic scenes - clean, with a detector's
// troubles (fragments, duplicates, false detections, people hidden from views),
// with hundreds of false detections, and degenerate frames.
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <vector>

#include "core/multi/associate.hpp"
#include "core/multi/hungarian.hpp"
#include "core/multi/multiway.hpp"
#include "rates.hpp"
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

// Three people walking circles inside a ring of five cameras (radius 5 m).
std::vector<scene::Actor> three_walkers() {
  return {scene::circle({0, 0}, 1.5, 0.0, 0.03), scene::circle({0.3, -0.2}, 0.8, 2.0, -0.05),
          scene::circle({-0.5, 0.6}, 2.2, 4.0, 0.02)};
}

scene::Rates run_scene(const Rig& rig, std::vector<scene::Actor> actors, const scene::Options& so, int frames,
                       unsigned seed, const AssociateOptions& ao = {}) {
  scene::Generator gen(rig, std::move(actors), so, seed);
  Associator assoc(rig, ao);
  scene::Rates r;
  for (int f = 0; f < frames; ++f) {
    const scene::Frame fr = gen.make(f);
    const Frame2D in = Frame2D::from_counts(fr.keypoints.data(), fr.counts.data(), fr.counts.size(), scene::kK);
    std::vector<int> owner;
    const std::vector<Person> people = assoc.run(in, &owner);
    r.add(fr, people, owner);
  }
  return r;
}

}  // namespace

// The Hungarian method against brute force on random square and rectangular
// problems, with forbidden entries.
static void test_hungarian(void**) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 5, m = 1 + (trial / 5) % 5;
    Eigen::MatrixXd c(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) c(i, j) = u(rng) < 0.2 ? 10.0 : u(rng);  // 10: forbidden (>= 1)
    const std::vector<int> a = assign_min_cost(c, 1.0);
    // Brute force over injective maps of the smaller side, forbidden priced at 1.
    double best = 1e18;
    std::vector<int> cols(static_cast<size_t>(std::max(n, m)));
    std::iota(cols.begin(), cols.end(), 0);
    do {
      double s = 0;
      if (n <= m)
        for (int i = 0; i < n; ++i) s += std::min(1.0, c(i, cols[static_cast<size_t>(i)]));
      else
        for (int j = 0; j < m; ++j) s += std::min(1.0, c(cols[static_cast<size_t>(j)], j));
      best = std::min(best, s);
    } while (std::next_permutation(cols.begin(), cols.end()));
    double got = 0;
    std::vector<char> used(static_cast<size_t>(m), 0);
    int assigned = 0;
    for (int i = 0; i < n; ++i)
      if (a[static_cast<size_t>(i)] >= 0) {
        assert_true(c(i, a[static_cast<size_t>(i)]) < 1.0);  // never a forbidden pair
        assert_false(used[static_cast<size_t>(a[static_cast<size_t>(i)])]);
        used[static_cast<size_t>(a[static_cast<size_t>(i)])] = 1;
        got += c(i, a[static_cast<size_t>(i)]);
        ++assigned;
      }
    got += std::min(n, m) - assigned;  // unassigned slots cost 1 each, as in the brute force
    assert_true(std::abs(got - best) < 1e-9);
  }
}

// Two people, three views: the direct affinity between view 0 and view 1
// prefers the wrong pairing (0.60 vs 0.55), the third view's pairs say
// otherwise; cycle consistency follows the third view.
static void test_multiway_cycle_consistency(void**) {
  // detections: view 0: a0 b0 (0, 1); view 1: a1 b1 (2, 3); view 2: a2 b2 (4, 5)
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, 6);
  auto set = [&](int i, int j, double v) { S(i, j) = S(j, i) = v; };
  set(0, 2, 0.55), set(1, 3, 0.55);  // right, weakly
  set(0, 3, 0.60), set(1, 2, 0.60);  // wrong, a little stronger
  set(0, 4, 0.9), set(2, 4, 0.9), set(1, 5, 0.9), set(3, 5, 0.9);
  const std::vector<int> view = {0, 0, 1, 1, 2, 2};
  MultiwayOptions o;
  MultiwayReport rep;
  const auto clusters = multiway_match(S, view, o, &rep);
  assert_int_equal(clusters.size(), 2);
  assert_true(clusters[0] == std::vector<int>({0, 2, 4}));
  assert_true(clusters[1] == std::vector<int>({1, 3, 5}));
  assert_int_equal(rep.components, 1);
  // The solution is a partial permutation matrix between every two views.
  int it = 0;
  const Eigen::MatrixXd X = multiway_solve(S, view, o, &it);
  assert_true(it > 0 && it <= o.max_iter);
  for (int i = 0; i < 6; ++i) {
    assert_true(std::abs(X(i, i) - 1) < 1e-12);
    for (int j = 0; j < 6; ++j) assert_true(X(i, j) >= 0 && X(i, j) <= 1 && std::abs(X(i, j) - X(j, i)) < 1e-12);
  }
  assert_true(X(0, 1) == 0 && X(2, 3) == 0 && X(4, 5) == 0);
}

// Clean detections (2 px noise, 5 % missed keypoints, 1 % outliers): every
// person is found whole.
static void test_clean_scene(void**) {
  const Rig rig = synth::ring(5, 5.0);
  const scene::Rates r = run_scene(rig, three_walkers(), {}, 60, 1);
  r.print("clean");
  assert_true(r.purity() == 1.0);
  assert_true(r.found_rate() == 1.0);
  assert_true(r.recall() >= 0.995);
}

// A detector's troubles at once: 10 % fragments, 10 % duplicates, an actor
// hidden from a view 20 % of the time, 3 false detections per view.
static void test_hard_scene(void**) {
  const Rig rig = synth::ring(5, 5.0);
  scene::Options so;
  so.fragment = 0.1;
  so.duplicate = 0.1;
  so.hide = 0.2;
  so.false_per_view = 3;
  const scene::Rates r = run_scene(rig, three_walkers(), so, 100, 2);
  r.print("hard");
  // Achieved (seed 2): 8 ghosts, purity 0.990, found 0.997, whole 0.997,
  // parts 0.986, false detections in real people 0.0007. The impure people
  // are two actors overlapping in one view; the ghosts, pairs of false
  // detections two views agree on by chance, do not last (test_tracker).
  assert_true(r.ghosts <= 15);
  assert_true(r.purity() >= 0.98);
  assert_true(r.found_rate() >= 0.99);
  assert_true(r.recall() >= 0.99);
  assert_true(r.part_recall() >= 0.97);
  assert_true(r.false_rate() <= 0.005);
}

// Hundreds of false detections (200 per view, person-shaped): no error, the
// real people found whole and pure. (Two views agree on some pairs of false
// detections by chance: those ghosts do not last, test_tracker.)
static void test_hundreds_of_false_detections(void**) {
  const Rig rig = synth::ring(5, 5.0);
  scene::Options so;
  so.false_per_view = 200;
  const scene::Rates r = run_scene(rig, three_walkers(), so, 3, 3);
  r.print("200 false per view");
  assert_true(r.found_rate() == 1.0);
  assert_true(r.purity() == 1.0);
  assert_true(r.recall() == 1.0);
  assert_true(r.false_rate() == 0.0);
}

// Nobody, one view, people in one view only, a one-camera rig: empty results.
static void test_degenerate_frames(void**) {
  const Rig rig = synth::ring(5, 5.0);
  Associator assoc(rig);
  std::vector<size_t> counts(5, 0);
  std::vector<int> owner = {7};
  Frame2D f = Frame2D::from_counts(nullptr, counts.data(), 5, scene::kK);
  assert_true(assoc.run(f, &owner).empty());
  assert_true(owner.empty());
  // Three people, all in view 2 only.
  scene::Generator gen(rig, three_walkers(), {}, 4);
  const scene::Frame fr = gen.make(0);
  std::vector<double> kp;
  size_t first = 0;
  for (size_t v = 0; v < 2; ++v) first += fr.counts[v];
  kp.assign(fr.keypoints.begin() + static_cast<long>(first * 75),
            fr.keypoints.begin() + static_cast<long>((first + fr.counts[2]) * 75));
  counts = {0, 0, fr.counts[2], 0, 0};
  f = Frame2D::from_counts(kp.data(), counts.data(), 5, scene::kK);
  assert_true(assoc.run(f, &owner).empty());
  assert_int_equal(owner.size(), fr.counts[2]);
  for (int o : owner) assert_int_equal(o, -1);
  // A one-camera rig.
  Rig one;
  one.add(rig[0]);
  Associator a1(one);
  counts = {fr.counts[0]};
  f = Frame2D::from_counts(fr.keypoints.data(), counts.data(), 1, scene::kK);
  assert_true(a1.run(f, &owner).empty());
  // NaN and negative confidences are absent keypoints, not errors.
  std::vector<double> bad = fr.keypoints;
  for (size_t i = 0; i < bad.size(); i += 7) bad[i] = std::nan("");
  for (size_t i = 2; i < bad.size(); i += 33) bad[i] = -1;
  f = Frame2D::from_counts(bad.data(), fr.counts.data(), 5, scene::kK);
  assert_true(assoc.run(f, &owner).size() <= 3);
  // Wrong view count.
  counts = {1, 1};
  f = Frame2D::from_counts(fr.keypoints.data(), counts.data(), 2, scene::kK);
  bool threw = false;
  try {
    assoc.run(f, &owner);
  } catch (const Error& e) {
    threw = e.code() == Errc::inval;
  }
  assert_true(threw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hungarian),
      cmocka_unit_test(test_multiway_cycle_consistency),
      cmocka_unit_test(test_clean_scene),
      cmocka_unit_test(test_hard_scene),
      cmocka_unit_test(test_hundreds_of_false_detections),
      cmocka_unit_test(test_degenerate_frames),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
