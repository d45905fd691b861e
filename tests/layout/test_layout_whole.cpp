// White-box tests of the whole-body layouts (builtin_whole.cpp): sizes, parts
// and skeletons; hands attached to SMPL-H's and SMPL-X's finger joints (by name,
// so the two joint numberings both work) and fingertip landmarks; face points to
// a model's face landmarks; on the 24-joint default body every finger and face
// point unattached without an error, with one warning per part.
// Project headers before cmocka.h (its fail() macro clashes with mvfit::fail).
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/layout/layout.hpp"
#include "core/layout/resolve.hpp"
#include "io/npz/default_model.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;

namespace {

std::vector<std::string> g_warnings;
void capture(int level, const char* message, void*) {
  if (level >= static_cast<int>(LogLevel::warning)) g_warnings.emplace_back(message);
}

struct Whole {
  const char* name;
  const char* body;  // the body layout it extends
  int size, face, left_hand;  // K, face points, index of left_hand_root
};
const Whole kWhole[] = {{"BODY_25_HANDS_FACE", "BODY_25", 137, 70, 25},
                        {"COCO_WHOLEBODY_133", "COCO_17", 133, 68, 91},
                        {"HALPE_136", "HALPE_26", 136, 68, 94}};

// n vertices on smplx's SMPL-H (52) or SMPL-X (55) tree, joints named by
// default_joint_names; the geometry does not matter for resolution.
Model model_of(int n, int joints) {
  Model m;
  m.name = "synthetic" + std::to_string(joints);
  m.v_template = MatX3::Zero(n, 3);
  m.shapedirs = MatX::Zero(3 * n, 1);
  m.j_regressor = MatX::Zero(joints, n);
  m.weights = MatX::Zero(n, joints);
  m.weights.col(0).setOnes();
  m.parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
  if (joints == 55) m.parents.insert(m.parents.end(), {15, 15, 15});
  for (int wrist : {20, 21}) {
    const int first = static_cast<int>(m.parents.size());
    for (int f = 0; f < 5; ++f) m.parents.insert(m.parents.end(), {wrist, first + 3 * f, first + 3 * f + 1});
  }
  m.faces = MatX3i::Zero(1, 3);
  m.joint_names = default_joint_names(joints);
  return m;
}

}  // namespace

static void test_sizes_parts_edges(void**) {
  for (const Whole& w : kWhole) {
    const Layout l = builtin_layout(w.name);
    const Layout body = builtin_layout(w.body);
    assert_string_equal(l.name.c_str(), w.name);
    assert_int_equal(l.size(), w.size);
    assert_int_equal(static_cast<int>(l.parts.size()), w.size);
    int counts[4] = {0, 0, 0, 0};
    for (KeypointPart p : l.parts) ++counts[static_cast<int>(p)];
    assert_int_equal(counts[1], 21);
    assert_int_equal(counts[2], 21);
    assert_int_equal(counts[3], w.face);
    // The body keypoints come first (COCO-WholeBody adds its 6 feet) and are the body layout's.
    for (int k = 0; k < body.size(); ++k) {
      assert_string_equal(l.keypoints[k].c_str(), body.keypoints[k].c_str());
      assert_true(l.part(k) == KeypointPart::body);
      assert_true(l.weights[k] == body.weights[k]);
    }
    assert_string_equal(l.keypoints[w.left_hand].c_str(), "left_hand_root");
    assert_string_equal(l.keypoints[w.left_hand + 8].c_str(), "left_forefinger4");
    assert_true(l.part(w.left_hand + 20) == KeypointPart::left_hand);
    std::set<std::string> names(l.keypoints.begin(), l.keypoints.end());
    assert_int_equal(names.size(), l.keypoints.size());
    // Hands: a chain of 4 per finger from the root, 20 edges each; faces none.
    assert_int_equal(static_cast<int>(l.edges.size()), static_cast<int>(body.edges.size()) + 40 +
                                                            (body.size() == 17 ? 6 : 0));
  }
  // COCO-WholeBody: the feet after the body, then the face, then the hands.
  const Layout c = builtin_layout("coco_wholebody_133");
  assert_string_equal(c.keypoints[17].c_str(), "left_big_toe");
  assert_string_equal(c.keypoints[22].c_str(), "right_heel");
  assert_true(c.part(23) == KeypointPart::face && c.part(90) == KeypointPart::face);
  assert_true(c.part(112) == KeypointPart::right_hand);
}

// SMPL-H and SMPL-X number their finger joints differently; the names bind both.
static void test_hands_on_smplh_and_smplx(void**) {
  for (int joints : {52, 55}) {
    Model m = model_of(300, joints);
    for (const std::string& n : standard_landmark_names()) {
      m.landmark_names.push_back(n);
      m.landmark_vertices.push_back(static_cast<int>(m.landmark_names.size()));
    }
    for (int i = 0; i < 68; ++i) {
      m.landmark_names.push_back("face_" + std::to_string(i));
      m.landmark_vertices.push_back(100 + i);
    }
    for (const Whole& w : kWhole) {
      const Layout l = builtin_layout(w.name);
      g_warnings.clear();
      log_set_sink(capture, nullptr, LogLevel::warning);
      const ResolvedLayout r = resolve(l, m);
      log_set_sink(nullptr, nullptr, LogLevel::warning);
      // Only OpenPose's two pupils (face_68, face_69) lack a landmark: one face warning.
      assert_int_equal(static_cast<int>(r.unattached.size()), w.face - 68);
      assert_int_equal(static_cast<int>(g_warnings.size()), w.face > 68 ? 1 : 0);
      const int first_finger = joints == 55 ? 25 : 22;  // left_index1
      for (int side = 0; side < 2; ++side) {
        const int root = w.left_hand + 21 * side;
        const KeypointTarget& t = r.targets[root];
        assert_true(t.attached && t.terms[0].kind == TargetTerm::Kind::joint);
        assert_int_equal(t.terms[0].index, 20 + side);  // the wrist
        // forefinger1..3 -> index1..3 (MANO's first finger), 4 -> the index tip landmark
        for (int s = 0; s < 3; ++s) {
          const TargetTerm& tt = r.targets[root + 5 + s].terms[0];
          assert_true(tt.kind == TargetTerm::Kind::joint);
          assert_int_equal(tt.index, first_finger + 15 * side + s);
          assert_int_equal(tt.frame, tt.index);
        }
        // thumb1 -> thumb1, the 13th finger joint in MANO's order (index, middle, pinky, ring, thumb)
        assert_int_equal(r.targets[root + 1].terms[0].index, first_finger + 15 * side + 12);
        // pinky_finger1 (17) -> pinky1, the 7th
        assert_int_equal(r.targets[root + 17].terms[0].index, first_finger + 15 * side + 6);
        const TargetTerm& tip = r.targets[root + 8].terms[0];
        assert_true(tip.kind == TargetTerm::Kind::vertex);
        assert_int_equal(tip.index, m.landmark_vertices[m.find_landmark(side ? "right_index_tip" : "left_index_tip")]);
      }
      const int face0 = l.find("face-0");
      assert_int_equal(r.targets[face0 + 30].terms[0].index, 130);
    }
  }
}

// The 24-joint default body: the body points attach as in the body layout, the
// fingers and face do not, and that is three warnings, no error.
static void test_default_body_leaves_hands_unattached(void**) {
  const Model& m = io::default_model();
  for (const Whole& w : kWhole) {
    const Layout l = builtin_layout(w.name);
    g_warnings.clear();
    log_set_sink(capture, nullptr, LogLevel::warning);
    const ResolvedLayout r = resolve(l, m);
    log_set_sink(nullptr, nullptr, LogLevel::warning);
    // Fingers (20 per hand; the roots are the wrists) and the whole face.
    assert_int_equal(static_cast<int>(r.unattached.size()), 40 + w.face);
    assert_int_equal(static_cast<int>(g_warnings.size()), 3);
    for (const std::string& g : g_warnings) assert_non_null(std::strstr(g.c_str(), "unattached"));
    for (int k = 0; k < l.size(); ++k) {
      const bool root = k == w.left_hand || k == w.left_hand + 21;
      assert_int_equal(r.targets[k].attached, l.part(k) == KeypointPart::body || root);
    }
  }
}

// SMPL-H on SMPL topology without a landmark table: the fingertips come from
// smplx's vertex ids, the face has none.
static void test_smplh_topology_tips(void**) {
  const Model m = model_of(6890, 52);
  log_set_sink(capture, nullptr, LogLevel::warning);
  const ResolvedLayout r = resolve(builtin_layout("HALPE_136"), m);
  log_set_sink(nullptr, nullptr, LogLevel::warning);
  assert_int_equal(static_cast<int>(r.unattached.size()), 68);
  assert_int_equal(r.targets[94 + 4].terms[0].index, 2746);   // left thumb tip
  assert_int_equal(r.targets[115 + 20].terms[0].index, 6133); // right pinky tip
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sizes_parts_edges),
      cmocka_unit_test(test_hands_on_smplh_and_smplx),
      cmocka_unit_test(test_default_body_leaves_hands_unattached),
      cmocka_unit_test(test_smplh_topology_tips),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
