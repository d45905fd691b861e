// The mvfit tool end to end: the demo scene (outputs exist, parse, match the
// truth, EasyMocap's Rh/Th convention holds), fit/triangulate on the demo's
// files, the Pose2Sim demo capture (skipped without ../shared), and every
// malformed input failing with a non-zero exit code, a message naming the
// problem, and nothing left behind.
#include <mvfit/mvfit.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <png.h>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_image_write.h>
#pragma GCC diagnostic pop


#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

#include "cli/cli_run.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string g_bin, g_tmp;

using mvfit::testing::contains;
using mvfit::testing::Run;

Run run(const std::string& args) { return mvfit::testing::run_tool(g_bin, args); }
json load(const std::string& path) { return mvfit::testing::load_json(path); }

// Nothing at out and no hidden temporary folder beside it.
void assert_nothing_left(const std::string& out) {
  assert_false(fs::exists(out));
  fs::path parent = fs::path(out).parent_path();
  if (!fs::is_directory(parent)) return;
  for (const auto& e : fs::directory_iterator(parent))
    assert_false(contains(e.path().filename().string(), ".partial"));
}

std::string demo_dir() { return g_tmp + "/demo"; }

// Generated once (group setup): a short demo with every output switched on.
int make_demo() {
  Run r = run("demo --out '" + demo_dir() + "' --seconds 0.4 --rate 15 --meshes obj --overlays 6 --seed 3");
  if (r.rc != 0) std::fprintf(stderr, "demo failed (%d):\n%s\n", r.rc, r.out.c_str());
  return r.rc;
}

void test_demo_outputs(void**) {
  const std::string d = demo_dir();
  json sum = load(d + "/summary.json");
  const int frames = sum["frames"];
  assert_int_equal(frames, 18);  // 3 motions x 0.4 s x 15 fps
  assert_int_equal(sum["fitted"].get<int>(), frames);
  for (int f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.json", f);
    json k3 = load(d + "/keypoints3d/" + name);
    assert_true(k3.is_array() && k3.size() == 1);
    assert_int_equal(k3[0]["id"].get<int>(), 0);
    assert_int_equal(k3[0]["keypoints3d"].size(), 25);
    for (const auto& kp : k3[0]["keypoints3d"]) assert_int_equal(kp.size(), 4);
    json sm = load(d + "/smpl/" + name);
    assert_int_equal(sm[0]["Rh"].size(), 1);
    assert_int_equal(sm[0]["Rh"][0].size(), 3);
    assert_int_equal(sm[0]["Th"][0].size(), 3);
    assert_int_equal(sm[0]["poses"][0].size(), 72);
    assert_int_equal(sm[0]["shapes"][0].size(), 10);
    for (int i = 0; i < 3; ++i) assert_true(sm[0]["poses"][0][i].get<double>() == 0.0);
    json fr = load(d + "/frames/" + name);
    assert_true(fr["fitted"].get<bool>());
    assert_int_equal(fr["pose"].size(), 72);
    assert_int_equal(fr["joints"].size(), 24);
    assert_int_equal(fr["diagnostics"]["stages"].size(), 2);
    std::snprintf(name, sizeof name, "%06d.obj", f);
    assert_true(fs::file_size(d + "/meshes/" + name) > 1000);
  }
  // Overlays every 6th fitted frame, one per camera.
  for (const char* f : {"000000", "000006", "000012"})
    for (int c = 1; c <= 4; ++c)
      assert_true(fs::exists(d + "/overlays/" + f + "_cam_0" + std::to_string(c) + ".png"));
  assert_false(fs::exists(d + "/overlays/000001_cam_01.png"));

  // Accuracy against the truth: 2 px noise at ~4.5 m (f = 1000 px) is ~9 mm per
  // view before triangulation averages 4 views; the fit adds model error. The
  // demo is seeded, so the figures repeat exactly; bounds are the figures when
  // last set (keypoints / 24 joints, mm: walk 7.87 / 17.20, reach 7.40 / 15.50,
  // squat 6.17 / 15.45, all 7.15 / 16.05; median reprojection 2.21 px: the prior
  // and limits relearned on today's body, joints past pi rewrapped; without the
  // rewrap the first squat frame keeps a right elbow at |theta| 4.3 on three
  // limits: squat 16.26 / 29.64) plus about 20 % for another compiler's
  // rounding moving Ipopt's stops.
  json acc = load(d + "/accuracy.json");
  const struct {
    const char* motion;
    double keypoints_mm, joints_mm;
  } kBound[] = {{"walk", 9.4, 20.6}, {"reach", 8.9, 18.6}, {"squat", 7.4, 18.5}, {"all", 8.6, 19.3}};
  for (const auto& b : kBound) {
    const double e = acc[b.motion]["mpjpe_keypoints_mm"], ej = acc[b.motion]["mpjpe_joints_mm"];
    std::printf("demo %s: keypoints %.2f mm (bound %.1f), joints %.2f mm (bound %.1f)\n", b.motion, e,
                b.keypoints_mm, ej, b.joints_mm);
    assert_true(e > 0 && e < b.keypoints_mm);
    assert_true(ej > 0 && ej < b.joints_mm);
  }
  assert_true(sum["median_reproj_error_px"].get<double>() < 2.7);
}

// EasyMocap's convention: R(Rh) * model(poses, shapes) + Th == the fit.
void test_easymocap_convention(void**) {
  const std::string d = demo_dir();
  json sm = load(d + "/smpl/000007.json")[0];
  json fr = load(d + "/frames/000007.json");
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  std::vector<double> betas = sm["shapes"][0].get<std::vector<double>>();
  std::vector<double> poses = sm["poses"][0].get<std::vector<double>>();
  std::vector<double> rh = sm["Rh"][0].get<std::vector<double>>(), th = sm["Th"][0].get<std::vector<double>>();
  std::vector<double> j0(72), j1(72);
  assert_int_equal(mvfit_model_forward(model, betas.data(), betas.size(), poses.data(), NULL, NULL, 0, j0.data(), 72), 0);
  double R[9];
  assert_int_equal(mvfit_rotation_to_matrix(R, rh.data()), 0);
  std::vector<double> pose = fr["pose"].get<std::vector<double>>(), trans = fr["trans"].get<std::vector<double>>();
  assert_int_equal(mvfit_model_forward(model, betas.data(), betas.size(), pose.data(), trans.data(), NULL, 0, j1.data(), 72), 0);
  double worst = 0;
  for (int j = 0; j < 24; ++j)
    for (int r = 0; r < 3; ++r) {
      double v = th[r];
      for (int c = 0; c < 3; ++c) v += R[3 * r + c] * j0[3 * j + c];
      worst = std::max(worst, std::abs(v - j1[3 * j + r]));
    }
  assert_true(worst < 1e-4);  // JSON rounding (1e-6 rad, 1e-6 m)
  // Rh is the global orientation the fit found.
  for (int i = 0; i < 3; ++i) assert_true(std::abs(rh[i] - pose[i]) < 1e-6);
  mvfit_model_free(model);
}

void test_demo_glb(void**) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  assert_true(loader.LoadBinaryFromFile(&m, &err, &warn, demo_dir() + "/take.glb"));
  assert_int_equal(m.nodes.size(), 1 + 24);
  assert_int_equal(m.skins.size(), 1);
  assert_int_equal(m.skins[0].joints.size(), 24);
  assert_int_equal(m.animations.size(), 1);
  const auto& in = m.accessors[m.animations[0].samplers[0].input];
  assert_int_equal(in.count, 18);
  assert_true(std::abs(in.maxValues.at(0) - 17 / 15.0) < 1e-5);
  const auto& pos = m.accessors[m.meshes[0].primitives[0].attributes.at("POSITION")];
  assert_int_equal(pos.minValues.size(), 3);
  assert_int_equal(pos.maxValues.size(), 3);
  // The rest mesh stands upright in glTF's Y-up: 1.4 .. 2.2 m tall.
  double h = pos.maxValues[1] - pos.minValues[1];
  assert_true(h > 1.4 && h < 2.2);
  assert_string_equal(m.nodes[1].name.c_str(), "pelvis");
}

void test_fit_and_triangulate_demo_files(void**) {
  const std::string d = demo_dir();
  std::string in = "--calib '" + d + "/input/calibration.toml' --keypoints '" + d + "/input/keypoints' --layout BODY_25";
  Run r = run("fit " + in + " --frames 0:5 --out '" + g_tmp + "/fit5'");
  assert_int_equal(r.rc, 0);
  assert_true(contains(r.out, "5 fitted"));
  assert_true(contains(r.out, "median reprojection error"));
  json sum = load(g_tmp + "/fit5/summary.json");
  assert_int_equal(sum["fitted"].get<int>(), 5);
  assert_true(fs::exists(g_tmp + "/fit5/take.glb"));
  assert_false(fs::exists(g_tmp + "/fit5/overlays"));  // opt-in
  r = run("triangulate " + in + " --out '" + g_tmp + "/tri'");
  assert_int_equal(r.rc, 0);
  assert_true(fs::exists(g_tmp + "/tri/keypoints3d/000017.json"));
  assert_false(fs::exists(g_tmp + "/tri/smpl"));
  // Triangulated keypoints are near the fit's targets of the same frame.
  json a = load(g_tmp + "/tri/keypoints3d/000003.json")[0]["keypoints3d"];
  json b = load(d + "/keypoints3d/000003.json")[0]["keypoints3d"];
  for (size_t k = 0; k < a.size(); ++k)
    for (int c = 0; c < 4; ++c) assert_true(std::abs(a[k][c].get<double>() - b[k][c].get<double>()) < 1e-6);
  // A non-empty --out is refused without --force, and replaced with it.
  r = run("triangulate " + in + " --out '" + g_tmp + "/tri'");
  assert_int_equal(r.rc, 4);
  assert_true(contains(r.out, "not empty"));
  r = run("triangulate " + in + " --frames 0:2 --force --out '" + g_tmp + "/tri'");
  assert_int_equal(r.rc, 0);
  assert_false(fs::exists(g_tmp + "/tri/keypoints3d/000017.json"));
}

// --images: overlays are drawn over each camera's own image (frame n = n-th file).
void test_overlays_on_images(void**) {
  const std::string d = demo_dir(), img = g_tmp + "/images";
  for (int c = 1; c <= 4; ++c) {
    std::string cam = "cam_0" + std::to_string(c);
    fs::create_directories(img + "/" + cam);
    // Solid red 1280 x 720 "photos".
    std::vector<unsigned char> red(1280 * 720 * 3);
    for (size_t i = 0; i < red.size(); i += 3) red[i] = 200;
    for (int f = 0; f < 2; ++f)
      assert_true(stbi_write_png((img + "/" + cam + "/img" + std::to_string(f) + ".png").c_str(), 1280, 720, 3,
                                 red.data(), 1280 * 3) != 0);
  }
  std::string in = "fit --calib '" + d + "/input/calibration.toml' --keypoints '" + d +
                   "/input/keypoints' --layout BODY_25 --overlays 1 --images '" + img + "'";
  Run r = run(in + " --frames 0:2 --out '" + g_tmp + "/ov'");
  assert_int_equal(r.rc, 0);
  std::string png = g_tmp + "/ov/overlays/000001_cam_03.png";
  assert_true(fs::exists(png));
  // Drawn over the background: a corner far from the person keeps the photo's red.
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  assert_true(png_image_begin_read_from_file(&pi, png.c_str()));
  pi.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(pi));
  assert_true(png_image_finish_read(&pi, nullptr, px.data(), 0, nullptr));
  assert_int_equal(pi.width, 1280);
  assert_int_equal(px[0], 200);
  assert_int_equal(px[1], 0);
  // A frame without an image is an input error that leaves nothing behind.
  r = run(in + " --frames 0:3 --out '" + g_tmp + "/ov2'");
  assert_int_equal(r.rc, 3);
  assert_true(contains(r.out, "no image for frame 2"));
  assert_nothing_left(g_tmp + "/ov2");
  // A broken image names the file.
  std::ofstream(img + "/cam_02/img0.png") << "broken";
  r = run(in + " --frames 0:1 --out '" + g_tmp + "/ov3'");
  assert_int_equal(r.rc, 3);
  assert_true(contains(r.out, "img0.png"));
  assert_nothing_left(g_tmp + "/ov3");
}

void test_pose2sim(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo/calibration/Calib_qualisys.toml");
  std::string root = std::string(MVFIT_SHARED_DATA) + "/pose2sim-demo";
  std::string out = g_tmp + "/p2s";
  Run r = run("fit --calib '" + root + "/calibration/Calib_qualisys.toml' --keypoints '" + root +
              "/S00_P00_T01_BalancingTrial/pose' --layout BODY_25B --frames 0:12 --overlays 12 --out '" + out + "'");
  if (r.rc != 0) std::printf("%s\n", r.out.c_str());
  assert_int_equal(r.rc, 0);
  json sum = load(out + "/summary.json");
  assert_int_equal(sum["frames"].get<int>(), 12);
  assert_int_equal(sum["fitted"].get<int>(), 12);
  assert_string_equal(sum["cameras_matched_by"].get<std::string>().c_str(), "name");
  // The calibration leaves 10-25 px per view; a wrong person or a mirrored
  // fit would be hundreds of px.
  double px = sum["median_reproj_error_px"];
  assert_true(px > 0 && px < 30.0);
  assert_true(sum["median_mpjpe_to_triangulation_mm"].get<double>() < 60.0);
  assert_true(fs::exists(out + "/overlays/000000_cam_01.png"));
  // The fitted person is upright in the Z-up lab and of human height.
  json fr = load(out + "/frames/000000.json");
  double zmin = 1e9, zmax = -1e9;
  for (const auto& j : fr["model_keypoints"])
    if (!j[2].is_null()) { zmin = std::min(zmin, j[2].get<double>()); zmax = std::max(zmax, j[2].get<double>()); }
  assert_true(zmax - zmin > 1.2 && zmax - zmin < 2.2);
}

// ---- malformed inputs: exit code, message, nothing left behind ----

struct Bad {
  std::string args, expect;
  int rc;
};

void expect_failure(const std::string& args, int rc, const std::string& expect, const std::string& out) {
  Run r = run(args + " --out '" + out + "'");
  if (r.rc != rc || !contains(r.out, expect))
    std::printf("args: %s\nrc %d (want %d)\n%s\n", args.c_str(), r.rc, rc, r.out.c_str());
  assert_int_equal(r.rc, rc);
  assert_true(contains(r.out, expect));
  assert_true(contains(r.out, "error"));
  assert_nothing_left(out);
}

void test_malformed_inputs(void**) {
  const std::string d = demo_dir(), t = g_tmp + "/bad";
  fs::create_directories(t);
  const std::string calib = d + "/input/calibration.toml", kps = d + "/input/keypoints";
  auto in = [](const std::string& c, const std::string& k, const std::string& l) {
    return "fit --calib '" + c + "' --keypoints '" + k + "' --layout " + l;
  };
  // Missing folder.
  expect_failure(in(calib, t + "/nowhere", "BODY_25"), 3, t + "/nowhere: no such folder", t + "/o1");
  // Camera count mismatch: 3 camera folders named unlike the 4 cameras.
  fs::create_directories(t + "/three");
  for (int c = 1; c <= 3; ++c)
    fs::copy(kps + "/cam_0" + std::to_string(c), t + "/three/view" + std::to_string(c));
  expect_failure(in(calib, t + "/three", "BODY_25"), 3, "camera count mismatch", t + "/o2");
  // Unknown layout.
  expect_failure(in(calib, kps, "BODY_99"), 2, "BODY_99: unknown layout", t + "/o3");
  // Bad JSON in one file.
  fs::copy(kps, t + "/badjson", fs::copy_options::recursive);
  std::string victim = t + "/badjson/cam_02/cam_02_000000000004_keypoints.json";
  assert_true(fs::exists(victim));
  std::ofstream(victim) << "{\"people\": [ {\"pose_keypoints_2d\": [1, 2,";
  expect_failure(in(calib, t + "/badjson", "BODY_25"), 3, "cam_02_000000000004_keypoints.json", t + "/o4");
  // Wrong layout for the detections (25 keypoints read as COCO_17).
  expect_failure(in(calib, kps, "COCO_17"), 3, "wrong --layout", t + "/o5");
  // Bad calibration: garbage, and a missing file.
  std::ofstream(t + "/garbage.toml") << "this is [not a calibration\n";
  expect_failure(in(t + "/garbage.toml", kps, "BODY_25"), 3, "garbage.toml", t + "/o6");
  expect_failure(in(t + "/absent.toml", kps, "BODY_25"), 3, "absent.toml", t + "/o7");
  // Unwritable --out: its parent is a file, or does not exist.
  std::ofstream(t + "/afile") << "x";
  expect_failure(in(calib, kps, "BODY_25"), 4, "afile", t + "/afile/out");
  expect_failure(in(calib, kps, "BODY_25"), 4, "does not exist", t + "/no/such/parent/out");
  // Bad values.
  expect_failure(in(calib, kps, "BODY_25") + " --person someone", 2, "--person", t + "/o8");
  expect_failure(in(calib, kps, "BODY_25") + " --frames 7", 2, "--frames", t + "/o9");
  expect_failure(in(calib, kps, "BODY_25") + " --frames 900:1000", 3, "no frames", t + "/o10");
  // Usage errors from the parser.
  Run r = run("fit --calib x");
  assert_int_equal(r.rc, 2);
  r = run("frobnicate");
  assert_int_equal(r.rc, 2);
}

void test_help_and_small_commands(void**) {
  for (const char* c : {"--help", "fit --help", "triangulate --help", "demo --help", "model --help",
                        "model info --help", "model export --help", "calib convert --help"}) {
    Run r = run(c);
    assert_int_equal(r.rc, 0);
    assert_true(contains(r.out, "Usage") || contains(r.out, "usage"));
  }
  Run r = run("model info");
  assert_int_equal(r.rc, 0);
  assert_true(contains(r.out, "makehuman") && contains(r.out, "joints:     24"));
  std::string obj = g_tmp + "/rest.obj";
  r = run("model export '" + obj + "' --betas 1 -0.5");
  assert_int_equal(r.rc, 0);
  assert_true(fs::file_size(obj) > 10000);
  r = run("model export '" + g_tmp + "/rest.xyz'");
  assert_int_equal(r.rc, 2);
  assert_false(fs::exists(g_tmp + "/rest.xyz"));
  // calib convert: TOML -> JSON -> YAML, read back by fit's loader each time.
  std::string calib = demo_dir() + "/input/calibration.toml";
  r = run("calib convert '" + calib + "' '" + g_tmp + "/c.json'");
  assert_int_equal(r.rc, 0);
  assert_true(contains(r.out, "4 cameras"));
  r = run("calib convert '" + g_tmp + "/c.json' '" + g_tmp + "/c.yml'");
  assert_int_equal(r.rc, 0);
  mvfit_rig* a = nullptr;
  mvfit_rig* b = nullptr;
  assert_int_equal(mvfit_rig_load(&a, calib.c_str()), 0);
  assert_int_equal(mvfit_rig_load(&b, (g_tmp + "/c.yml").c_str()), 0);
  mvfit_camera_desc ca, cb;
  assert_int_equal(mvfit_rig_camera(&ca, a, 2), 0);
  assert_int_equal(mvfit_rig_camera(&cb, b, 2), 0);
  assert_true(std::abs(ca.fx - cb.fx) < 1e-9 && std::abs(ca.translation[1] - cb.translation[1]) < 1e-9);
  mvfit_rig_free(a);
  mvfit_rig_free(b);
  r = run("calib convert '" + calib + "' '" + g_tmp + "/c.txt'");
  assert_int_equal(r.rc, 2);
  r = run("calib convert '" + calib + "' '" + g_tmp + "/nodir/c.toml'");
  assert_int_equal(r.rc, 4);
  assert_nothing_left(g_tmp + "/nodir/c.toml");
}

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("mvfit_cli_");
  if (g_tmp.empty()) return -1;
  return make_demo() == 0 ? 0 : -1;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: test_cli PATH_TO_MVFIT\n");
    return 2;
  }
  g_bin = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_demo_outputs),
      cmocka_unit_test(test_easymocap_convention),
      cmocka_unit_test(test_demo_glb),
      cmocka_unit_test(test_fit_and_triangulate_demo_files),
      cmocka_unit_test(test_overlays_on_images),
      cmocka_unit_test(test_pose2sim),
      cmocka_unit_test(test_malformed_inputs),
      cmocka_unit_test(test_help_and_small_commands),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, setup, teardown));
}
