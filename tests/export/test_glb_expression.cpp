// SMPL-X's expressions in a take's .glb (mvfit_glb_options version 2,
// mvfit_glb_writer_add_frames): the mesh carries the model's expression
// directions as morph targets and the animation a weights track, so a viewer
// shows the fitted face, not only the jaw. Read back with Debian's tinygltf
// (glb_scene_reader.hpp) and played as a viewer plays it:
//  - the targets are the model's directions, the weights the frames' values;
//  - at zero pose every frame is mvfit_model_forward_expression's mesh (float
//    precision); posed, it differs only by what glTF cannot carry (the joints
//    do not move with the expression), bounded by that joint motion;
//  - without the morph targets the face is far off: they are what shows it;
//  - version 1 options, the old add call and every refusal.
// argv[1]: tests/whole_body's folder holding make_hands.py's smplx_face.npz.
#include <mvfit/mvfit.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "export/glb_scene_reader.hpp"
#include "temp_dir.hpp"

// cmocka last: it defines a fail() macro that clashes with iostreams.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

constexpr int NE = 10, NJ = 55, F = 8, NB = 2, JAW = 22;
std::string g_dir, g_tmp;
const double kBetas[NB] = {0.7, -0.4};

mvfit_model* load_face_model() {
  mvfit_model* m = nullptr;
  const std::string p = g_dir + "/smplx_face.npz";
  if (mvfit_model_load(&m, p.c_str()) != MVFIT_OK) fail_msg("%s: %s", p.c_str(), mvfit_error_last()->message);
  size_t ne = 0;
  assert_int_equal(mvfit_model_num_expression(&ne, m), MVFIT_OK);
  assert_int_equal(ne, NE);
  return m;
}

// Frames 0-3 at zero pose (translated), 4-7 posed: the jaw open, the head and
// an arm turned, the root rotated. Every frame its own expression.
void make_take(std::vector<double>& poses, std::vector<double>& trans, std::vector<double>& expr) {
  poses.assign(3 * NJ * F, 0.0);
  trans.assign(3 * F, 0.0);
  expr.assign(NE * F, 0.0);
  for (int f = 0; f < F; ++f) {
    trans[3 * f] = 0.1 * f, trans[3 * f + 1] = 0.9, trans[3 * f + 2] = -0.05 * f;
    for (int e = 0; e < NE; ++e) expr[NE * f + e] = 1.5 * std::sin(0.7 * f + 1.1 * e);
    if (f < 4) continue;
    double* p = &poses[3 * NJ * f];
    p[1] = 0.4 * (f - 3);              // root about y
    p[3 * 15 + 0] = 0.3, p[3 * 15 + 1] = -0.2;  // head
    p[3 * 16 + 2] = -0.9;              // left shoulder
    p[3 * JAW] = 0.25;                 // jaw open
  }
}

std::string write_take(mvfit_model* m, const char* name, bool with_expr) {
  std::vector<double> poses, trans, expr;
  make_take(poses, trans, expr);
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.fps = 30;
  o.num_expression = NE;
  const std::string path = g_tmp + "/" + name;
  mvfit_glb_writer* w = nullptr;
  assert_int_equal(mvfit_glb_writer_new(&w, path.c_str(), m, &o), MVFIT_OK);
  // Two batches; the second starts mid-take.
  for (int f0 : {0, 3}) {
    const int n = f0 == 0 ? 3 : F - 3;
    const int rc = mvfit_glb_writer_add_frames(w, &poses[3 * NJ * f0], &trans[3 * f0],
                                               with_expr ? &expr[NE * f0] : nullptr, static_cast<size_t>(n));
    if (rc != MVFIT_OK) fail_msg("add_frames: %s", mvfit_error_last()->message);
  }
  assert_int_equal(mvfit_glb_writer_finish(w, kBetas, NB), MVFIT_OK);
  mvfit_glb_writer_free(w);
  return path;
}

// The one mesh node (the body) of a one-body take.
int mesh_node(const tinygltf::Model& g) {
  for (size_t n = 0; n < g.nodes.size(); ++n)
    if (g.nodes[n].mesh >= 0) return static_cast<int>(n);
  fail_msg("no mesh node");
  return -1;
}

void test_morph_targets_and_weights(void**) {
  mvfit_model* m = load_face_model();
  const std::string path = write_take(m, "expr.glb", true);
  mvfit::testing::GlbScene s;
  assert_true(s.load(path));
  const int node = mesh_node(s.m);
  const auto& mesh = s.m.meshes.at(static_cast<size_t>(s.m.nodes[static_cast<size_t>(node)].mesh));
  const auto& prim = mesh.primitives.at(0);
  assert_int_equal(prim.targets.size(), NE);
  assert_int_equal(mesh.weights.size(), NE);
  for (double w : mesh.weights) assert_true(w == 0.0);
  const tinygltf::Value& names = mesh.extras.Get("targetNames");
  assert_true(names.IsArray() && names.ArrayLen() == NE);
  assert_string_equal(names.Get(3).Get<std::string>().c_str(), "expression_3");

  // Each target is the model's direction: at zero pose, the mesh with one unit
  // coefficient minus the neutral mesh.
  const size_t nv = s.m.accessors[prim.attributes.at("POSITION")].count;
  std::vector<double> v0(3 * nv), v1(3 * nv), one(NE, 0.0);
  const double zero_pose[3 * NJ] = {0}, zero_t[3] = {0, 0, 0};
  assert_int_equal(mvfit_model_forward_expression(v0.data(), nv, nullptr, 0, m, kBetas, NB, nullptr, 0, zero_pose,
                                                  zero_t), MVFIT_OK);
  double worst_dir = 0, largest = 0;
  for (int e = 0; e < NE; ++e) {
    one.assign(NE, 0.0);
    one[e] = 1.0;
    assert_int_equal(mvfit_model_forward_expression(v1.data(), nv, nullptr, 0, m, kBetas, NB, one.data(), NE,
                                                    zero_pose, zero_t), MVFIT_OK);
    const float* d = s.data<float>(prim.targets[static_cast<size_t>(e)].at("POSITION"));
    for (size_t i = 0; i < 3 * nv; ++i) {
      worst_dir = std::max(worst_dir, std::abs(d[i] - (v1[i] - v0[i])));
      largest = std::max(largest, std::abs(v1[i] - v0[i]));
    }
  }
  std::printf("morph targets: within %.2g m of the model's directions (largest displacement %.3f m)\n", worst_dir,
              largest);
  assert_true(largest > 1e-3);    // the fixture's directions move the face by millimetres at least
  assert_true(worst_dir < 1e-7);  // float storage of values below 0.1 m

  // The weights track holds every frame's values, and a viewer plays them.
  std::vector<double> poses, trans, expr;
  make_take(poses, trans, expr);
  double worst_w = 0;
  for (int f = 0; f < F; ++f) {
    const std::vector<double> w = s.weights(node, f / 30.0);
    assert_int_equal(w.size(), NE);
    for (int e = 0; e < NE; ++e) worst_w = std::max(worst_w, std::abs(w[e] - expr[NE * f + e]));
  }
  assert_true(worst_w < 1e-6);  // float storage of values of magnitude <= 1.5

  // Played back: at zero pose the viewer's mesh is the model's forward pass
  // with the expression; posed, glTF's joints stay where the shape puts them
  // (smplx regresses them with the expression), so the difference is bounded
  // by how far the expression moves the joints (twice it: a rotated joint's
  // transform moves by (I - R) of the shift). Without the targets the face
  // is off by the expression's displacement.
  std::vector<double> ref(3 * nv), j0(3 * NJ), je(3 * NJ);
  double worst_rest = 0, worst_posed = 0, worst_bound = 0, worst_without = 0;
  for (int f = 0; f < F; ++f) {
    assert_int_equal(mvfit_model_forward_expression(ref.data(), nv, nullptr, 0, m, kBetas, NB, &expr[NE * f], NE,
                                                    &poses[3 * NJ * f], &trans[3 * f]), MVFIT_OK);
    const std::vector<Eigen::Vector3d> got = s.vertices(node, f / 30.0), bare = s.vertices(node, f / 30.0, false);
    double err = 0, without = 0;
    for (size_t i = 0; i < nv; ++i) {
      err = std::max(err, (got[i] - Eigen::Vector3d(&ref[3 * i])).norm());
      without = std::max(without, (bare[i] - Eigen::Vector3d(&ref[3 * i])).norm());
    }
    assert_int_equal(mvfit_model_forward_expression(nullptr, 0, j0.data(), NJ, m, kBetas, NB, nullptr, 0, zero_pose,
                                                    zero_t), MVFIT_OK);
    assert_int_equal(mvfit_model_forward_expression(nullptr, 0, je.data(), NJ, m, kBetas, NB, &expr[NE * f], NE,
                                                    zero_pose, zero_t), MVFIT_OK);
    double shift = 0;
    for (int k = 0; k < NJ; ++k)
      shift = std::max(shift, (Eigen::Vector3d(&je[3 * k]) - Eigen::Vector3d(&j0[3 * k])).norm());
    if (f < 4) worst_rest = std::max(worst_rest, err);
    else worst_posed = std::max(worst_posed, err), worst_bound = std::max(worst_bound, 2 * shift);
    worst_without = std::max(worst_without, without);
    if (f >= 4) assert_true(err <= 2 * shift + 1e-6);
  }
  std::printf("played back: zero pose within %.2g m, posed within %.2g m (joint-shift bound %.2g m); "
              "without the targets %.4f m off\n", worst_rest, worst_posed, worst_bound, worst_without);
  // float32 positions (1.2e-7 m steps at 1-2 m): 1e-6 as test_export's.
  assert_true(worst_rest < 1e-6);
  assert_true(worst_without > 20 * std::max(worst_rest, worst_posed));
  mvfit_model_free(m);
}

// NULL expressions: the neutral face in every frame (weights 0), as with the
// old mvfit_glb_writer_add; the targets are still there for an editor.
void test_neutral_and_old_add(void**) {
  mvfit_model* m = load_face_model();
  const std::string path = write_take(m, "neutral.glb", false);
  mvfit::testing::GlbScene s;
  assert_true(s.load(path));
  const int node = mesh_node(s.m);
  for (int f = 0; f < F; ++f)
    for (double w : s.weights(node, f / 30.0)) assert_true(w == 0.0);

  // mvfit_glb_writer_add on a writer of E = 10: the same file.
  std::vector<double> poses, trans, expr;
  make_take(poses, trans, expr);
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.fps = 30;
  o.num_expression = NE;
  const std::string p2 = g_tmp + "/neutral_add.glb";
  mvfit_glb_writer* w = nullptr;
  assert_int_equal(mvfit_glb_writer_new(&w, p2.c_str(), m, &o), MVFIT_OK);
  assert_int_equal(mvfit_glb_writer_add(w, poses.data(), trans.data(), F), MVFIT_OK);
  assert_int_equal(mvfit_glb_writer_finish(w, kBetas, NB), MVFIT_OK);
  mvfit_glb_writer_free(w);
  mvfit::testing::GlbScene s2;
  assert_true(s2.load(p2));
  assert_true(s2.m.buffers[0].data == s.m.buffers[0].data);
  mvfit_model_free(m);
}

// A version 1 struct (16 bytes, no num_expression) is filled and read as such:
// nothing beyond it is touched, and a writer made from it has no targets.
void test_version1_options(void**) {
  unsigned char buf[sizeof(mvfit_glb_options)];
  std::memset(buf, 0xAB, sizeof buf);
  mvfit_glb_options* o = reinterpret_cast<mvfit_glb_options*>(buf);
  assert_int_equal(mvfit_glb_options_init(o, 1), MVFIT_OK);
  assert_int_equal(o->version, 1);
  assert_true(o->fps == 30.0);
  for (size_t i = offsetof(mvfit_glb_options, num_expression); i < sizeof buf; ++i) assert_int_equal(buf[i], 0xAB);
  mvfit_model* m = load_face_model();
  std::vector<double> poses, trans, expr;
  make_take(poses, trans, expr);
  const std::string path = g_tmp + "/v1.glb";
  mvfit_glb_writer* w = nullptr;
  assert_int_equal(mvfit_glb_writer_new(&w, path.c_str(), m, o), MVFIT_OK);  // garbage after byte 16 ignored
  // E = 0: expression values are ignored.
  assert_int_equal(mvfit_glb_writer_add_frames(w, poses.data(), trans.data(), expr.data(), F), MVFIT_OK);
  assert_int_equal(mvfit_glb_writer_finish(w, kBetas, NB), MVFIT_OK);
  mvfit_glb_writer_free(w);
  mvfit::testing::GlbScene s;
  assert_true(s.load(path));
  assert_true(s.m.meshes.at(0).primitives.at(0).targets.empty());
  for (const auto& ch : s.m.animations.at(0).channels) assert_true(ch.target_path != "weights");
  assert_int_equal(mvfit_glb_options_init(o, 3), MVFIT_EVERSION);
  mvfit_model_free(m);
}

void test_refusals(void**) {
  mvfit_model* m = load_face_model();
  mvfit_model* d = nullptr;
  assert_int_equal(mvfit_model_new_default(&d), MVFIT_OK);
  std::vector<double> poses, trans, expr;
  make_take(poses, trans, expr);
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  const std::string path = g_tmp + "/bad.glb";
  mvfit_glb_writer* w = nullptr;
  // More expressions than the model has; any on a model without them.
  o.num_expression = NE + 1;
  assert_int_equal(mvfit_glb_writer_new(&w, path.c_str(), m, &o), MVFIT_EINVAL);
  assert_null(w);
  assert_non_null(std::strstr(mvfit_error_last()->message, "exceeds the model's 10 expression directions"));
  o.num_expression = 1;
  assert_int_equal(mvfit_glb_writer_new(&w, path.c_str(), d, &o), MVFIT_EINVAL);
  // The one-shot writers and the scene take no expression values.
  double dp[72] = {0}, dt[3] = {0, 0, 0};
  assert_int_equal(mvfit_glb_write_model(path.c_str(), d, nullptr, 0, dp, dt, 1, &o), MVFIT_EINVAL);
  assert_non_null(std::strstr(mvfit_error_last()->message, "mvfit_glb_writer_add_frames"));
  mvfit_glb_scene_writer* sw = nullptr;
  assert_int_equal(mvfit_glb_scene_writer_new(&sw, path.c_str(), d, &o), MVFIT_EINVAL);
  assert_null(sw);
  // A NaN expression: the batch is refused whole and the writer goes on.
  o.num_expression = NE;
  assert_int_equal(mvfit_glb_writer_new(&w, path.c_str(), m, &o), MVFIT_OK);
  expr[NE * 2 + 4] = NAN;
  assert_int_equal(mvfit_glb_writer_add_frames(w, poses.data(), trans.data(), expr.data(), 3), MVFIT_ENONFINITE);
  assert_non_null(std::strstr(mvfit_error_last()->message, "expressions"));
  expr[NE * 2 + 4] = 0.5;
  assert_int_equal(mvfit_glb_writer_add_frames(w, poses.data(), trans.data(), expr.data(), 2), MVFIT_OK);
  assert_int_equal(mvfit_glb_writer_add_frames(nullptr, poses.data(), trans.data(), expr.data(), 1), MVFIT_EINVAL);
  assert_int_equal(mvfit_glb_writer_add_frames(w, nullptr, trans.data(), expr.data(), 1), MVFIT_EINVAL);
  assert_int_equal(mvfit_glb_writer_finish(w, kBetas, NB), MVFIT_OK);
  assert_int_equal(mvfit_glb_writer_add_frames(w, poses.data(), trans.data(), expr.data(), 1), MVFIT_EINVAL);
  mvfit_glb_writer_free(w);
  mvfit::testing::GlbScene s;
  assert_true(s.load(path));
  assert_int_equal(s.m.accessors[s.m.animations.at(0).samplers.at(0).input].count, 2);
  mvfit_model_free(d);
  mvfit_model_free(m);
}

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("mvfit-glb-expr");
  return g_tmp.empty() ? -1 : 0;
}
int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: test_glb_expression DIR_WITH_smplx_face.npz\n");
    return 2;
  }
  g_dir = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_morph_targets_and_weights),
      cmocka_unit_test(test_neutral_and_old_add),
      cmocka_unit_test(test_version1_options),
      cmocka_unit_test(test_refusals),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
