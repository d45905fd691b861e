// White-box tests of core/layout: the built-in tables, their skeletons, and
// attachment resolution against the default body, a synthetic SMPL-topology model
// and a model lacking landmarks.
// The project headers come before cmocka.h, whose fail() macro would clash
// with mvfit::fail.
#include <array>
#include <cmath>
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
void start_capture() {
  g_warnings.clear();
  log_set_sink(capture, nullptr, LogLevel::warning);
}
void stop_capture() { log_set_sink(nullptr, nullptr, LogLevel::warning); }

// A model with n vertices on SMPL's tree; geometry is irrelevant for resolution.
Model synthetic_model(int n) {
  Model m;
  m.name = "synthetic" + std::to_string(n);
  m.v_template = MatX3::Zero(n, 3);
  for (int i = 0; i < n; ++i) m.v_template(i, 1) = i * 1e-4;
  m.shapedirs = MatX::Zero(3 * n, 1);
  m.posedirs = MatX::Zero(3 * n, (9 * (kSmplJoints - 1)));
  m.j_regressor = MatX::Zero(kSmplJoints, n);
  for (int j = 0; j < kSmplJoints; ++j) m.j_regressor(j, j) = 1.0;
  m.weights = MatX::Zero(n, kSmplJoints);
  m.weights.col(0).setOnes();
  const int parents[kSmplJoints] = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8,
                                   9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  m.parents.assign(parents, parents + kSmplJoints);
  m.faces = MatX3i::Zero(1, 3);
  m.faces << 0, 1, 2;
  return m;
}

int expected_size(const std::string& name) {
  if (name == "BODY_25" || name == "BODY_25B") return 25;
  if (name == "COCO_17") return 17;
  return 26;
}

// The body layouts (the whole-body ones have their own suite, test_layout_whole).
const std::vector<std::string>& body_layouts() {
  static const std::vector<std::string> names = {"BODY_25", "BODY_25B", "COCO_17", "HALPE_26"};
  return names;
}

int landmark_terms(const Layout& l) {
  int n = 0;
  for (const auto& a : l.attachments)
    for (const auto& t : a.terms) n += t.joint < 0;
  return n;
}

}  // namespace

static void test_builtin_sizes_and_names(void**) {
  assert_int_equal(builtin_layout_names().size(), 7);
  for (const std::string& name : body_layouts()) {
    const Layout l = builtin_layout(name);
    assert_string_equal(l.name.c_str(), name.c_str());
    assert_int_equal(l.size(), expected_size(name));
    assert_int_equal(l.weights.size(), l.keypoints.size());
    assert_int_equal(l.attachments.size(), l.keypoints.size());
    std::set<std::string> names(l.keypoints.begin(), l.keypoints.end());
    assert_int_equal(names.size(), l.keypoints.size());
    for (double w : l.weights) assert_true(w > 0 && w <= 1);
  }
  // Case-insensitive lookup.
  assert_int_equal(builtin_layout("body_25b").size(), 25);
  assert_int_equal(builtin_layout("Halpe_26").size(), 26);
}

static void test_builtin_unknown(void**) {
  try {
    builtin_layout("BODY_135");
    fail_msg("no error");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::notfound));
    for (const char* n : {"BODY_135", "BODY_25,", "BODY_25B", "COCO_17", "HALPE_26"})
      assert_non_null(std::strstr(e.what(), n));
  }
}

// Each built-in skeleton is a spanning tree: K-1 edges, one root, every keypoint
// reachable, indices valid.
static void test_builtin_edges_form_tree(void**) {
  for (const std::string& name : body_layouts()) {
    const Layout l = builtin_layout(name);
    const int k = l.size();
    assert_int_equal(static_cast<int>(l.edges.size()), k - 1);
    std::vector<int> parent(k, -1);
    for (const Edge& e : l.edges) {
      assert_true(e.parent >= 0 && e.parent < k && e.child >= 0 && e.child < k);
      assert_int_equal(parent[e.child], -1);
      parent[e.child] = e.parent;
    }
    int roots = 0;
    for (int i = 0; i < k; ++i) {
      roots += parent[i] < 0;
      int steps = 0, j = i;
      while (parent[j] >= 0 && steps <= k) j = parent[j], ++steps;
      assert_true(steps <= k);  // no cycle
    }
    assert_int_equal(roots, 1);
  }
}

// design.md section 3's BODY_25 -> SMPL map (24.. = landmarks), except the neck,
// the midpoint of the shoulder points (a COCO-trained detector's neck), and MidHip, the midpoint of the two hip
// points (the detector's mid-hip is not SMPL's pelvis joint; issue 11).
static void test_body25_matches_design_map(void**) {
  const int map[25] = {24, 12, 17, 19, 21, 16, 18, 20, 0, 2, 5, 8, 1, 4, 7,
                       25, 26, 27, 28, 29, 30, 31, 32, 33, 34};
  const char* lms[11] = {"nose", "right_eye", "left_eye", "right_ear", "left_ear",
                         "left_big_toe", "left_small_toe", "left_heel", "right_big_toe",
                         "right_small_toe", "right_heel"};
  const Layout l = builtin_layout("BODY_25");
  for (int k = 0; k < 25; ++k) {
    const auto& terms = l.attachments[k].terms;
    if (k == 1) {  // the midpoint of the layout's two shoulder points, their offsets included
      assert_int_equal(terms.size(), 2);
      for (size_t t = 0; t < 2; ++t) {
        const auto& sh = l.attachments[t == 0 ? 5 : 2].terms.at(0);  // LShoulder, RShoulder
        assert_true(terms[t].coef == 0.5);
        assert_int_equal(terms[t].joint, sh.joint);
        assert_int_equal(terms[t].frame, sh.frame);
        for (int c = 0; c < 3; ++c) assert_true(terms[t].offset[c] == sh.offset[c]);
      }
      continue;
    }
    if (k == 8) {
      assert_int_equal(terms.size(), 2);
      for (size_t t = 0; t < 2; ++t) {
        assert_true(terms[t].coef == 0.5);
        assert_true(terms[t].joint == (t == 0 ? 1 : 2));
        // each half is its side's hip point, offset included
        const AttachTerm& hip = l.attachments[t == 0 ? 12 : 9].terms[0];
        assert_true(terms[t].offset == hip.offset && terms[t].frame_joint() == hip.frame_joint());
      }
      continue;
    }
    assert_int_equal(terms.size(), 1);
    if (map[k] < 24) {
      assert_int_equal(terms[0].joint, map[k]);
    } else {
      assert_int_equal(terms[0].joint, -1);
      assert_string_equal(terms[0].landmark.c_str(), lms[map[k] - 24]);
    }
  }
  // Hips and mid-hip: full weight with their offset (docs/layouts.md); the
  // neck, a blend between the model's points, reduced.
  for (int k : {8, 9, 12}) assert_true(l.weights[k] == 1.0);
  assert_true(l.weights[10] == 1.0);
  assert_true(l.weights[1] == 0.7);
}

static void test_smpl_topology_uses_smplx_ids(void**) {
  const Model m = synthetic_model(6890);
  start_capture();
  for (const std::string& name : body_layouts()) {
    const Layout l = builtin_layout(name);
    const ResolvedLayout r = resolve(l, m);
    assert_int_equal(r.targets.size(), l.keypoints.size());
    assert_true(r.unattached.empty());
    std::set<int> distinct(r.vertex_ids.begin(), r.vertex_ids.end());
    assert_int_equal(distinct.size(), r.vertex_ids.size());
    for (int k = 0; k < l.size(); ++k) {
      const auto& t = r.targets[k];
      assert_true(t.attached);
      assert_int_equal(t.terms.size(), l.attachments[k].terms.size());
      for (size_t i = 0; i < t.terms.size(); ++i) {
        const AttachTerm& a = l.attachments[k].terms[i];
        const TargetTerm& tt = t.terms[i];
        assert_true(tt.coef == a.coef);
        if (a.joint >= 0) {
          assert_int_equal(static_cast<int>(tt.kind), static_cast<int>(TargetTerm::Kind::joint));
          assert_int_equal(tt.index, a.joint);
        } else {
          assert_int_equal(static_cast<int>(tt.kind), static_cast<int>(TargetTerm::Kind::vertex));
          assert_int_equal(tt.index, smpl_landmark_vertex(a.landmark));
          assert_int_equal(r.vertex_ids[tt.slot], tt.index);
        }
      }
    }
  }
  assert_int_equal(g_warnings.size(), 0);
  stop_capture();
  // The design's smplx ids, spot-checked, and head_top = 411 (mvfit's choice).
  assert_int_equal(smpl_landmark_vertex("nose"), 332);
  assert_int_equal(smpl_landmark_vertex("right_eye"), 6260);
  assert_int_equal(smpl_landmark_vertex("left_ear"), 583);
  assert_int_equal(smpl_landmark_vertex("right_heel"), 6787);
  assert_int_equal(smpl_landmark_vertex("head_top"), 411);
  assert_int_equal(smpl_landmark_vertex("chin"), -1);
  // BODY_25 on SMPL: 11 landmark vertices; BODY_25B adds head_top.
  assert_int_equal(resolve(builtin_layout("BODY_25"), m).vertex_ids.size(), 11);
  assert_int_equal(resolve(builtin_layout("BODY_25B"), m).vertex_ids.size(), 12);
}

// A non-SMPL model with no landmark table: every landmark keypoint is unattached,
// with one warning each, and no vertex is ever referenced.
static void test_model_without_landmarks(void**) {
  const Model m = synthetic_model(500);
  for (const std::string& name : body_layouts()) {
    const Layout l = builtin_layout(name);
    start_capture();
    const ResolvedLayout r = resolve(l, m);
    stop_capture();
    assert_true(r.vertex_ids.empty());
    int expect = 0;
    for (int k = 0; k < l.size(); ++k) {
      bool needs = false;
      for (const auto& t : l.attachments[k].terms) needs |= t.joint < 0;
      expect += needs;
      assert_int_equal(r.targets[k].attached, !needs);
      if (needs) assert_true(r.targets[k].terms.empty());
    }
    assert_true(expect > 0 && expect <= landmark_terms(l));
    assert_int_equal(static_cast<int>(r.unattached.size()), expect);
    assert_int_equal(static_cast<int>(g_warnings.size()), expect);
    assert_non_null(std::strstr(g_warnings[0].c_str(), "unattached"));
    assert_non_null(std::strstr(g_warnings[0].c_str(), l.keypoints[r.unattached[0]].c_str()));
  }
}

// A model with a landmark table naming a vertex out of range: unattached with a
// warning, never an out-of-range vertex. A standard name the table lacks
// (head_top) falls back to the smplx id of the model's topology (6890: SMPL's).
static void test_partial_landmark_table(void**) {
  Model m = synthetic_model(6890);
  for (const std::string& n : standard_landmark_names()) {
    if (n == "head_top") continue;  // missing
    m.landmark_names.push_back(n);
    m.landmark_vertices.push_back(n == "nose" ? 7000 : 100 + static_cast<int>(m.landmark_names.size()));
  }
  start_capture();
  const Layout l = builtin_layout("BODY_25B");
  const ResolvedLayout r = resolve(l, m);
  stop_capture();
  // Nose (0, vertex 7000 >= 6890) is unattached: the table's entry wins over the
  // smplx id. HeadTop (18, absent from the table) is SMPL's vertex 411.
  assert_int_equal(r.unattached.size(), 1);
  assert_int_equal(r.unattached[0], 0);
  assert_int_equal(g_warnings.size(), 1);
  assert_non_null(std::strstr(g_warnings[0].c_str(), "7000"));
  assert_int_equal(r.targets[18].terms.size(), 1);
  assert_int_equal(r.targets[18].terms[0].index, 411);
  for (int v : r.vertex_ids) assert_true(v > 100 && v < 6890);
  const int le = l.find("LEye");
  assert_int_equal(r.targets[le].terms[0].index, 100 + 3);  // left_eye is 3rd in the table
}

// Built-in layouts on the embedded default body: everything attaches, and the
// attachments are anatomically where their names say (left = +x, up = +y).
static void test_default_model_attachments(void**) {
  const Model& m = io::default_model();
  for (const std::string& name : body_layouts()) {
    const Layout l = builtin_layout(name);
    start_capture();
    const ResolvedLayout r = resolve(l, m);
    stop_capture();
    assert_true(r.unattached.empty());
    assert_int_equal(g_warnings.size(), 0);
    MatX3 pts(static_cast<Eigen::Index>(r.vertex_ids.size()), 3);
    for (size_t i = 0; i < r.vertex_ids.size(); ++i) {
      assert_true(r.vertex_ids[i] >= 0 && r.vertex_ids[i] < m.num_vertices());
      pts.row(static_cast<Eigen::Index>(i)) = m.v_template.row(r.vertex_ids[i]);
    }
    std::vector<std::array<double, 3>> p(l.size());
    std::vector<double> rest_rot(9 * kSmplJoints, 0.0);  // the rest pose: identities
    for (int j = 0; j < kSmplJoints; ++j) rest_rot[9 * j] = rest_rot[9 * j + 4] = rest_rot[9 * j + 8] = 1.0;
    for (int k = 0; k < l.size(); ++k)
      eval_target(r.targets[k], m.j_template.data(), pts.data(), rest_rot.data(), p[k].data());
    for (int k = 0; k < l.size(); ++k) {
      const std::string& n = l.keypoints[k];
      const bool left = n.rfind("L", 0) == 0 || n.rfind("left", 0) == 0;
      const bool right = n.rfind("R", 0) == 0 || n.rfind("right", 0) == 0;
      if (left) assert_true(p[k][0] > 0.01);
      if (right) assert_true(p[k][0] < -0.01);
    }
    // Head keypoints above the shoulders, feet below the knees.
    const bool coco = name == "COCO_17";
    const int nose = l.find(coco ? "nose" : "Nose");
    const int lsh = l.find(coco ? "left_shoulder" : "LShoulder");
    const int lkn = l.find(coco ? "left_knee" : "LKnee");
    const int lank = l.find(coco ? "left_ankle" : "LAnkle");
    assert_true(p[nose][1] > p[lsh][1] + 0.1);
    assert_true(p[lank][1] < p[lkn][1] - 0.2);
    assert_true(p[nose][2] > p[lsh][2]);  // the nose points forward (+z)
    if (!coco) {
      const int heel = l.find("LHeel"), toe = l.find("LBigToe");
      assert_true(p[toe][2] > p[heel][2] + 0.1);  // toes in front of the heel
    }
  }
}

static void test_eval_target_blend(void**) {
  KeypointTarget t;
  t.attached = true;
  t.terms = {{TargetTerm::Kind::joint, 1, -1, 0.25}, {TargetTerm::Kind::vertex, 42, 1, 0.75}};
  double joints[72] = {0};
  joints[3] = 4, joints[4] = 8, joints[5] = -4;
  const double points[6] = {100, 100, 100, 0, 4, 8};
  double out[3];
  eval_target(t, joints, points, nullptr, out);
  assert_true(std::fabs(out[0] - 1.0) < 1e-12 && std::fabs(out[1] - 5.0) < 1e-12 &&
              std::fabs(out[2] - 5.0) < 1e-12);
  t.attached = false;
  eval_target(t, joints, points, nullptr, out);
  assert_true(std::isnan(out[0]) && std::isnan(out[1]) && std::isnan(out[2]));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_builtin_sizes_and_names),
      cmocka_unit_test(test_builtin_unknown),
      cmocka_unit_test(test_builtin_edges_form_tree),
      cmocka_unit_test(test_body25_matches_design_map),
      cmocka_unit_test(test_smpl_topology_uses_smplx_ids),
      cmocka_unit_test(test_model_without_landmarks),
      cmocka_unit_test(test_partial_landmark_table),
      cmocka_unit_test(test_default_model_attachments),
      cmocka_unit_test(test_eval_target_blend),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
