// `mvfit fit` with models of other skeletons, end to end: a human-shaped SMPL-H
// and SMPL-X (tests/whole_body/make_hands.py: the default body with finger,
// jaw and eye joints) filmed by 4 cameras, their BODY_25_HANDS_FACE keypoints
// written by this test as OpenPose's whole-body JSON (body, hands and face in
// their own arrays) with 1 px noise, fitted by the tool with the take
// refinement on. Checked here with the C API and readers that share no code
// with the tool:
//  - the fitted fingers and body against the truth this test posed;
//  - every output holds the model's joints: frames/*.json (J joints, 3J pose),
//    EasyMocap's smpl/*.json (156 / 165 poses, SMPL-X's expression) whose
//    R(Rh) * model(poses, shapes) + Th reproduces the fitted joints,
//    keypoints3d/ (137 rows), take.bvh (finger joints, reproducing the joints
//    to 1 mm), csv/joints.csv (J named columns), take.glb (finger nodes);
//  - the summary gives the error per part (body, hands, face);
//  - offsets learned on a finger joint move it in `fit --offsets`; an offsets
//    file made for SMPL's hand joints is refused with a message.
// argv[1]: the mvfit tool; argv[2]: the folder of smplh_hands.npz, smplx_hands.npz
// and smplx_face.npz.
#include <mvfit/mvfit.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "cli/cli_run.hpp"
#include "common/capi_test.h"
#include "export/bvh_reader.hpp"
#define fail_scene fail_msg
#include "whole_body/hands_scene.h"

namespace fs = std::filesystem;
using json = nlohmann::json;
using mvfit::testing::contains;
using mvfit::testing::Run;

namespace {

constexpr int kK = 137, kViews = 4, kFrames = 12;
std::string g_bin, g_models, g_tmp;
std::vector<std::vector<double>> g_truth;  // per frame: the SMPL-H's 137 keypoints (NaN: unattached)
std::vector<std::vector<double>> g_truth_pose;

Run run(const std::string& args) { return mvfit::testing::run_tool(g_bin, args); }
std::string model_path(const char* name) { return g_models + "/" + name; }
double dist(const double* a, const double* b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

mvfit_model* load_model(const std::string& path) {
  mvfit_model* m = nullptr;
  if (mvfit_model_load(&m, path.c_str()) != MVFIT_OK) fail_msg("%s: %s", path.c_str(), mvfit_error_last()->message);
  return m;
}

json frame_json(const std::string& out, const char* folder, long f) {
  char n[64];
  std::snprintf(n, sizeof n, "/%s/%06ld.json", folder, f);
  return mvfit::testing::load_json(out + n);
}

// The capture on disk as `mvfit fit` reads it: calibration.toml and OpenPose
// whole-body JSON per camera. The truth (the layout's keypoints on the model)
// goes to g_truth.
std::string write_capture(const std::string& dir, const char* model_file, int nj) {
  mvfit_model* m = load_model(model_path(model_file));
  assert_int_equal(mvfit_model_num_joints(m), nj);
  mvfit_layout* l = nullptr;
  assert_int_equal(mvfit_layout_builtin(&l, "BODY_25_HANDS_FACE"), MVFIT_OK);
  mvfit_rig* rig = ring_rig(kViews, 3.0, 1.4, 1200.0, 0.4);
  fs::create_directories(dir);
  assert_int_equal(mvfit_rig_save(rig, (dir + "/calibration.toml").c_str(), MVFIT_CALIB_TOML), MVFIT_OK);
  uint64_t rng = 15;
  const double trans[3] = {0.1, 0.95, -0.1}, betas[2] = {0.5, -0.3};
  std::vector<double> pose(3 * static_cast<size_t>(nj)), truth(3 * kK), obs(kViews * kK * 3);
  g_truth.clear();
  g_truth_pose.clear();
  for (int f = 0; f < kFrames; ++f) {
    // hands_scene.h poses SMPL-H's order; SMPL-X's fingers start 3 joints later.
    std::vector<double> h(3 * 52);
    scene_pose(h.data(), 52, 0.3, 0.3 + 0.05 * f, 0.1 * f);
    std::fill(pose.begin(), pose.end(), 0.0);
    std::copy(h.begin(), h.begin() + 66, pose.begin());
    std::copy(h.begin() + 66, h.end(), pose.begin() + 3 * (nj - 30));
    assert_int_equal(mvfit_layout_keypoints(truth.data(), kK, nullptr, l, m, betas, 2, pose.data(), trans), MVFIT_OK);
    scene_observe(obs.data(), rig, kViews, truth.data(), kK, 1.0, &rng);
    g_truth.push_back(truth);
    g_truth_pose.push_back(pose);
    for (int v = 0; v < kViews; ++v) {
      const std::string cam = "cam" + std::to_string(v), folder = dir + "/keypoints/" + cam;
      fs::create_directories(folder);
      const double* o = &obs[static_cast<size_t>(v) * kK * 3];
      auto part = [&](int from, int n) { return std::vector<double>(o + 3 * from, o + 3 * (from + n)); };
      json person{{"person_id", {-1}},
                  {"pose_keypoints_2d", part(0, 25)},
                  {"hand_left_keypoints_2d", part(25, 21)},
                  {"hand_right_keypoints_2d", part(46, 21)},
                  {"face_keypoints_2d", part(67, 70)}};
      char name[64];
      std::snprintf(name, sizeof name, "/%s_%012d_keypoints.json", cam.c_str(), f);
      std::ofstream(folder + name) << json{{"version", 1.3}, {"people", {person}}}.dump() << "\n";
    }
  }
  mvfit_rig_free(rig);
  mvfit_layout_free(l);
  mvfit_model_free(m);
  return "--calib '" + dir + "/calibration.toml' --keypoints '" + dir + "/keypoints' --layout BODY_25_HANDS_FACE";
}

std::string smplh_out() { return g_tmp + "/smplh_fit"; }

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("mvfit_cli_whole_");
  if (g_tmp.empty()) return -1;
  const std::string in = write_capture(g_tmp + "/smplh_cap", "smplh_hands.npz", 52);
  Run r = run("fit " + in + " --model '" + model_path("smplh_hands.npz") + "' --up y --export glb,bvh,csv --out '" +
              smplh_out() + "'");
  std::printf("%s", r.out.c_str());
  return r.rc == 0 ? 0 : -1;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

// The hand points past the roots (25, 46) and the body's 25, against the truth.
void test_fingers_and_body_fitted(void**) {
  double worst_finger = 0, worst_body = 0, sum_finger = 0;
  for (long f = 0; f < kFrames; ++f) {
    const json j = frame_json(smplh_out(), "frames", f);
    assert_true(j["fitted"].get<bool>());
    std::vector<double> got(3 * kK);
    for (int k = 0; k < kK; ++k)
      for (int c = 0; c < 3; ++c)
        got[3 * k + c] = j["model_keypoints"][k][c].is_null() ? NAN : j["model_keypoints"][k][c].get<double>();
    const double finger = scene_finger_error(got.data(), g_truth[f].data());
    const double body = scene_error(got.data(), g_truth[f].data(), 0, 25);
    assert_true(std::isnan(got[3 * (kK - 1)]));  // the face: no landmarks on this model
    worst_finger = std::max(worst_finger, finger);
    worst_body = std::max(worst_body, body);
    sum_finger += finger;
  }
  std::printf("fingers: mean %.2f mm, worst frame %.2f mm; body worst frame %.2f mm\n", 1e3 * sum_finger / kFrames,
              1e3 * worst_finger, 1e3 * worst_body);
  // Achieved: fingers 1.34 mm worst frame (0.96 mm mean), body 2.03 mm (1 px
  // noise, 4 views, refined). The bounds leave ~50 % for other platforms'
  // rounding and Ipopt paths; fingers left at rest (0.3 rad per joint from the
  // truth) are 1-3 cm off.
  assert_true(worst_finger < 0.0020);
  assert_true(worst_body < 0.0030);
}

// frames/*.json and EasyMocap's files hold the SMPL-H's 52 joints, and
// R(Rh) * model(poses, shapes) + Th is the fit (EasyMocap's convention).
void test_outputs_have_the_models_joints(void**) {
  mvfit_model* m = load_model(model_path("smplh_hands.npz"));
  std::vector<double> joints(3 * 52);
  double worst = 0;
  for (long f = 0; f < kFrames; f += 5) {
    const json fr = frame_json(smplh_out(), "frames", f);
    assert_int_equal(fr["joints"].size(), 52);
    assert_int_equal(fr["pose"].size(), 156);
    assert_int_equal(fr["keypoints3d"].size(), kK);
    const json k3 = frame_json(smplh_out(), "keypoints3d", f);
    assert_int_equal(k3[0]["keypoints3d"].size(), kK);
    const json sm = frame_json(smplh_out(), "smpl", f)[0];
    const std::vector<double> poses = sm["poses"][0].get<std::vector<double>>();
    const std::vector<double> shapes = sm["shapes"][0].get<std::vector<double>>();
    const std::vector<double> rh = sm["Rh"][0].get<std::vector<double>>(), th = sm["Th"][0].get<std::vector<double>>();
    assert_int_equal(poses.size(), 156);  // EasyMocap reads 156 values as SMPL-H's full pose
    assert_false(sm.contains("expression"));
    assert_true(poses[0] == 0 && poses[1] == 0 && poses[2] == 0);
    assert_int_equal(mvfit_model_forward(m, shapes.data(), shapes.size(), poses.data(), nullptr, nullptr, 0,
                                         joints.data(), joints.size()),
                     MVFIT_OK);
    double R[9];
    assert_int_equal(mvfit_rotation_to_matrix(R, rh.data()), MVFIT_OK);
    for (int j = 0; j < 52; ++j) {
      double w[3], want[3];
      for (int r = 0; r < 3; ++r)
        w[r] = R[3 * r] * joints[3 * j] + R[3 * r + 1] * joints[3 * j + 1] + R[3 * r + 2] * joints[3 * j + 2] + th[r];
      for (int c = 0; c < 3; ++c) want[c] = fr["joints"][j][c].get<double>();
      worst = std::max(worst, dist(w, want));
    }
    // Fingers were fitted, not left at rest: some finger rotation is large.
    double most = 0;
    for (size_t i = 66; i < 156; ++i) most = std::max(most, std::abs(poses[i]));
    assert_true(most > 0.2);
  }
  std::printf("EasyMocap smpl/ against frames/ joints: worst %.2e m\n", worst);
  assert_true(worst < 1e-4);  // the files keep 1e-6 (rad, m)
  mvfit_model_free(m);
}

// take.bvh: a joint per model joint, named by the model, reproducing the fitted
// joints (frames/*.json) to 1 mm; csv/joints.csv has the 52 named columns.
void test_take_files_have_finger_joints(void**) {
  const bvhtest::Bvh b = bvhtest::read_bvh(smplh_out() + "/take.bvh");
  assert_int_equal(b.frames, kFrames);
  mvfit_model* m = load_model(model_path("smplh_hands.npz"));
  double worst = 0;
  for (long f = 0; f < kFrames; ++f) {
    const json j = frame_json(smplh_out(), "frames", f);
    const auto got = b.pose(static_cast<int>(f));
    for (int k = 0; k < 52; ++k) {
      const char* name = nullptr;
      assert_int_equal(mvfit_model_joint_name(m, k, &name), MVFIT_OK);
      const int i = b.find(name);
      if (i < 0) fail_msg("take.bvh has no joint %s", name);
      double want[3], have[3];
      for (int c = 0; c < 3; ++c) want[c] = j["joints"][k][c].get<double>(), have[c] = got[i][c] / 100.0;  // cm
      worst = std::max(worst, dist(want, have));
    }
  }
  std::printf("take.bvh against frames/*.json joints (52): worst %.2e m\n", worst);
  assert_true(worst < 1e-3);
  std::ifstream csv(smplh_out() + "/csv/joints.csv");
  std::string header;
  std::getline(csv, header);
  assert_true(contains(header, "left_index1") && contains(header, "right_thumb3"));
  mvfit_model_free(m);
  // take.glb: a node per joint, the fingers among them (gltf_validator validates
  // a whole-body take of the demo).
  std::ifstream glb(smplh_out() + "/take.glb", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(glb)), std::istreambuf_iterator<char>());
  assert_true(bytes.size() > 20 && bytes.compare(0, 4, "glTF") == 0);
  assert_true(contains(bytes, "\"left_pinky3\"") && contains(bytes, "\"right_thumb1\""));
}

// The error per part, printed and in summary.json.
void test_summary_per_part(void**) {
  const json s = mvfit::testing::load_json(smplh_out() + "/summary.json");
  assert_true(s.contains("parts"));
  std::vector<std::string> names;
  for (const json& p : s["parts"]) names.push_back(p["part"].get<std::string>());
  assert_true((names == std::vector<std::string>{"body", "left hand", "right hand", "face"}));
  assert_int_equal(s["parts"][1]["keypoints"].get<int>(), 21);
  assert_int_equal(s["parts"][1]["attached"].get<int>(), 21);
  assert_int_equal(s["parts"][3]["attached"].get<int>(), 0);  // no face landmarks on this model
  const double hand = s["parts"][1]["median_mpjpe_to_triangulation_mm"].get<double>();
  assert_true(hand > 0 && hand < 10);  // the triangulation's own error is a few mm
}

// offsets learn on the SMPL-H fit: a finger joint (left_index3, joint 24) whose
// truth sits 5 mm along the wrist's x (and 2 along z) is learned in its SMPL
// frame joint (the wrist), and `fit --offsets` moves that joint, and no other,
// by exactly that.
// World rotation (row-major) of joint `j` for `pose`: the chain of local
// rotations from the root.
void world_rotation(double* R, const mvfit_model* m, const std::vector<double>& pose, int j) {
  std::vector<int32_t> parents(52);
  assert_int_equal(mvfit_model_joint_parents(parents.data(), parents.size(), nullptr, m), MVFIT_OK);
  double acc[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (; j >= 0; j = parents[static_cast<size_t>(j)]) {  // acc = R(j) * acc, root last
    double L[9], t[9];
    assert_int_equal(mvfit_rotation_to_matrix(L, &pose[3 * static_cast<size_t>(j)]), MVFIT_OK);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) t[3 * r + c] = L[3 * r] * acc[c] + L[3 * r + 1] * acc[3 + c] + L[3 * r + 2] * acc[6 + c];
    std::copy(t, t + 9, acc);
  }
  std::copy(acc, acc + 9, R);
}

void test_offsets_on_finger_joints(void**) {
  mvfit_model* m = load_model(model_path("smplh_hands.npz"));
  const double local[3] = {0.005, 0.0, 0.002};  // in the left wrist's frame (joint 20)
  std::vector<std::vector<double>> planted;
  json truth{{"joints", {"lindex3"}}, {"units", "m"}, {"frames", json::array()}};
  for (long f = 0; f < kFrames; ++f) {
    const json j = frame_json(smplh_out(), "frames", f);
    double R[9];
    world_rotation(R, m, j["pose"].get<std::vector<double>>(), 20);
    std::vector<double> w(3);
    for (int r = 0; r < 3; ++r) w[r] = R[3 * r] * local[0] + R[3 * r + 1] * local[1] + R[3 * r + 2] * local[2];
    planted.push_back(w);
    const json& p = j["joints"][24];
    truth["frames"].push_back(
        {{"0", {{p[0].get<double>() + w[0], p[1].get<double>() + w[1], p[2].get<double>() + w[2]}}}});
  }
  mvfit_model_free(m);
  std::ofstream(g_tmp + "/truth.json") << truth.dump();
  std::ofstream(g_tmp + "/map.json")
      << R"({"format": "mvfit-joint-map-1", "joints": [{"truth": "lindex3", "point": "joint:left_index3"}]})";
  const std::string model = " --model '" + model_path("smplh_hands.npz") + "'";
  Run r = run("offsets learn --fit '" + smplh_out() + "' --truth '" + g_tmp + "/truth.json' --map '" + g_tmp +
              "/map.json' --out '" + g_tmp + "/off.json'" + model);
  mvfit::testing::expect_run(r, 0, "left_wrist");  // the frame joint named
  r = run("fit --calib '" + g_tmp + "/smplh_cap/calibration.toml' --keypoints '" + g_tmp +
          "/smplh_cap/keypoints' --layout BODY_25_HANDS_FACE --up y --no-glb --offsets '" + g_tmp + "/off.json' --out '" +
          g_tmp + "/with_offsets'" + model);
  if (r.rc != 0) fail_msg("fit --offsets failed (%d):\n%s", r.rc, r.out.c_str());
  double worst = 0, others = 0;
  for (long f = 0; f < kFrames; ++f) {
    const json a = frame_json(smplh_out(), "frames", f), b = frame_json(g_tmp + "/with_offsets", "frames", f);
    for (int k = 0; k < 52; ++k) {
      double d[3];
      for (int c = 0; c < 3; ++c) d[c] = b["joints"][k][c].get<double>() - a["joints"][k][c].get<double>();
      const std::vector<double>& w = planted[static_cast<size_t>(f)];
      if (k == 24) worst = std::max(worst, std::hypot(d[0] - w[0], d[1] - w[1], d[2] - w[2]));
      else others = std::max(others, std::hypot(d[0], d[1], d[2]));
    }
  }
  std::printf("offset on left_index3: worst %.2e m from the planted one; other joints moved %.2e m\n", worst, others);
  // The planted offset is constant in the wrist's frame, so it is learned back
  // exactly up to the files' rounding (1e-7 m); other joints are untouched.
  assert_true(worst < 1e-6);
  assert_true(others < 1e-9);
  // The default body cannot read this fit's frames (52 joints).
  r = run("offsets learn --fit '" + smplh_out() + "' --truth '" + g_tmp + "/truth.json' --map '" + g_tmp +
          "/map.json' --out '" + g_tmp + "/off0.json'");
  mvfit::testing::expect_run(r, 2, "pass the same --model");
}

// SMPL-X: EasyMocap's 165 poses and 10 expression values; the fit runs.
void test_smplx(void**) {
  const std::string in = write_capture(g_tmp + "/smplx_cap", "smplx_hands.npz", 55);
  const std::string out = g_tmp + "/smplx_fit";
  Run r = run("fit " + in + " --model '" + model_path("smplx_hands.npz") + "' --frames 0:4 --no-refine --out '" +
              out + "'");
  if (r.rc != 0) fail_msg("fit failed (%d):\n%s", r.rc, r.out.c_str());
  assert_true(contains(r.out, "left hand"));
  double worst = 0;
  for (long f = 0; f < 4; ++f) {
    const json sm = frame_json(out, "smpl", f)[0];
    assert_int_equal(sm["poses"][0].size(), 165);
    assert_true((sm["expression"][0].get<std::vector<double>>() == std::vector<double>(10, 0.0)));
    const json fr = frame_json(out, "frames", f);
    assert_int_equal(fr["joints"].size(), 55);
    std::vector<double> got(3 * kK);
    for (int k = 0; k < kK; ++k)
      for (int c = 0; c < 3; ++c)
        got[3 * k + c] = fr["model_keypoints"][k][c].is_null() ? NAN : fr["model_keypoints"][k][c].get<double>();
    worst = std::max(worst, scene_finger_error(got.data(), g_truth[f].data()));
  }
  std::printf("SMPL-X fingers: worst frame %.2f mm\n", 1e3 * worst);
  assert_true(worst < 0.0036);  // per-frame fits, no refinement: 2.41 mm achieved, ~50 % margin
}

// A .glb's morph weights per key (its JSON and BIN chunks read here): the one
// mesh must have `targets` morph targets named in extras.targetNames and the
// animation one weights channel.
std::vector<std::vector<float>> glb_morph_weights(const std::string& path, size_t targets) {
  std::ifstream f(path, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto u32 = [&](size_t at) {
    uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return static_cast<size_t>(v);
  };
  assert_true(b.size() > 28 && b.compare(0, 4, "glTF") == 0);
  const size_t jlen = u32(12);
  const json g = json::parse(b.substr(20, jlen));
  const size_t bin = 20 + jlen + 8;
  assert_int_equal(g["meshes"].size(), 1);
  assert_int_equal(g["meshes"][0]["primitives"][0]["targets"].size(), targets);
  assert_int_equal(g["meshes"][0]["extras"]["targetNames"].size(), targets);
  int out = -1;
  for (const auto& ch : g["animations"][0]["channels"])
    if (ch["target"]["path"] == "weights") {
      assert_int_equal(out, -1);
      out = g["animations"][0]["samplers"][ch["sampler"].get<size_t>()]["output"].get<int>();
    }
  assert_true(out >= 0);
  const json& a = g["accessors"][static_cast<size_t>(out)];
  const json& v = g["bufferViews"][a["bufferView"].get<size_t>()];
  const size_t n = a["count"].get<size_t>(), at = bin + v.value("byteOffset", 0) + a.value("byteOffset", 0);
  assert_int_equal(n % targets, 0);
  std::vector<std::vector<float>> keys(n / targets, std::vector<float>(targets));
  for (size_t k = 0; k < n; ++k) std::memcpy(&keys[k / targets][k % targets], b.data() + at + 4 * k, 4);
  return keys;
}

// SMPL-X with a face (make_hands.py --smplx --face, posed at the neutral face
// with the jaw closed): the face stage runs, EasyMocap's expression holds its
// coefficients (not the zeros of a face that was not fitted, small for this
// neutral truth), and the summary's face part has its 70 points attached.
void test_smplx_face(void**) {
  const std::string in = write_capture(g_tmp + "/face_cap", "smplx_face.npz", 55);
  // Per-frame fits, then the CLI's defaults (the take refinement keeps each
  // frame's jaw and expression from its per-frame fit).
  for (const char* mode : {" --no-refine", ""}) {
    const std::string out = g_tmp + "/face_fit" + (*mode ? "_frames" : "_take");
    Run r = run("fit " + in + " --model '" + model_path("smplx_face.npz") + "' --frames 0:4" + mode + " --out '" +
                out + "'");
    if (r.rc != 0) fail_msg("fit failed (%d):\n%s", r.rc, r.out.c_str());
    double worst_expr = 0, worst_face = 0;
    for (long f = 0; f < 4; ++f) {
      const json sm = frame_json(out, "smpl", f)[0];
      const std::vector<double> e = sm["expression"][0].get<std::vector<double>>();
      assert_int_equal(e.size(), 10);
      assert_true(std::any_of(e.begin(), e.end(), [](double v) { return v != 0.0; }));
      for (double v : e) worst_expr = std::max(worst_expr, std::abs(v));
      const json fr = frame_json(out, "frames", f);
      std::vector<double> got(3 * kK);
      for (int k = 0; k < kK; ++k)
        for (int c = 0; c < 3; ++c)
          got[3 * k + c] = fr["model_keypoints"][k][c].is_null() ? NAN : fr["model_keypoints"][k][c].get<double>();
      worst_face = std::max(worst_face, scene_error(got.data(), g_truth[f].data(), 67, kK));
    }
    // take.glb plays the fitted face: 10 morph targets and each frame's
    // expression in the weights track (floats).
    const std::vector<std::vector<float>> w = glb_morph_weights(out + "/take.glb", 10);
    assert_int_equal(w.size(), 4);
    double worst_w = 0;
    for (long f = 0; f < 4; ++f) {
      const std::vector<double> e = frame_json(out, "smpl", f)[0]["expression"][0].get<std::vector<double>>();
      for (size_t k = 0; k < 10; ++k) worst_w = std::max(worst_w, std::abs(w[f][k] - e[k]));
    }
    assert_true(worst_w < 1e-6);
    const json s = mvfit::testing::load_json(out + "/summary.json");
    assert_int_equal(s["parts"][3]["attached"].get<int>(), 70);
    std::printf("SMPL-X face%s: worst |expression| %.3f (truth 0), worst face keypoint error %.2f mm\n", mode,
                worst_expr, 1e3 * worst_face);
    const size_t line = r.out.find("  face ");
    assert_true(line != std::string::npos);
    std::printf("%s\n", r.out.substr(line, r.out.find('\n', line) - line).c_str());
    // 1 px noise: 0.340 / 0.340 and 1.31 / 1.24 mm achieved (per frame / take;
    // the face well under the triangulation's few mm); bounds with ~75 % margin
    // for solver paths.
    assert_true(worst_expr < 0.6);
    assert_true(worst_face < 0.0024);
  }
}

// Offsets expressed in SMPL's hand joint (22, left_hand), which SMPL-H does not
// have at 22 (left_index1): refused before any frame is fitted.
void test_offsets_for_another_skeleton_refused(void**) {
  const std::string path = g_tmp + "/smpl_offsets.json";
  std::ofstream(path) << R"({"format": "mvfit-offsets-1", "units": "m", "layout": "", "model": "makehuman",
    "note": "", "offsets": [{"point": "joint:left_wrist", "frame_joint": "left_hand", "offset": [0.01, 0, 0],
    "samples": 3, "rms_before": 0.01, "rms_after": 0.005}]})";
  Run r = run("fit " + std::string("--calib '") + g_tmp + "/smplh_cap/calibration.toml' --keypoints '" + g_tmp +
              "/smplh_cap/keypoints' --layout BODY_25_HANDS_FACE --model '" + model_path("smplh_hands.npz") +
              "' --offsets '" + path + "' --out '" + g_tmp + "/refused'");
  mvfit::testing::expect_run(r, 3, "left_hand");
  assert_true(contains(r.out, "--offsets"));
  assert_false(fs::exists(g_tmp + "/refused"));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MVFIT_BINARY MODELS_DIR\n", argv[0]);
    return 2;
  }
  g_bin = argv[1];
  g_models = argv[2];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fingers_and_body_fitted),
      cmocka_unit_test(test_outputs_have_the_models_joints),
      cmocka_unit_test(test_take_files_have_finger_joints),
      cmocka_unit_test(test_summary_per_part),
      cmocka_unit_test(test_offsets_for_another_skeleton_refused),
      cmocka_unit_test(test_offsets_on_finger_joints),
      cmocka_unit_test(test_smplx),
      cmocka_unit_test(test_smplx_face),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
