// `mvfit fit` with several people, end to end: a generated capture (three
// bodies of the embedded model, their own shapes, walking past each other
// before five cameras, 1.5 px noise, the people in shuffled order in every
// view, a false detection per view) is fitted with ids - every person found in
// every frame, no identity switch, each body within a few mm of its truth,
// EasyMocap's multi-person files, one take.glb scene with every person (each
// person's joints in it the fit's, hidden outside its frames), overlays coloured by
// id; --person ID keeps one, --max-people N caps them, an unknown id is named;
// a single-person capture gives exactly what --person auto gives. The
// Pose2Sim demo's bystander leaves the main person's files unchanged. Every
// take.glb passes the Khronos glTF validator (0 errors, 0 warnings). On
// ../shared/data/shelf (skipped when absent unless MVFIT_REQUIRE_SHARED_DATA):
// actors 0-2 each one stable id, arm and leg PCP of the fitted bodies.
#include <mvfit/mvfit.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}
#include <png.h>

#include "cli/cli_run.hpp"
#include "common/shared_data.hpp"
#include "export/glb_scene_reader.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using mvfit::testing::contains;
using mvfit::testing::Run;

namespace {

constexpr int K = 25, V = 5, P = 3, F = 30;
std::string g_bin, g_tmp, g_node, g_validator;

Run run(const std::string& args) { return mvfit::testing::run_tool(g_bin, args); }
json load(const std::string& path) { return mvfit::testing::load_json(path); }
std::string q(const std::string& p) { return "'" + p + "'"; }
std::string path(const std::string& rel) { return g_tmp + "/" + rel; }

// The Khronos glTF validator (npm gltf-validator, installed by tests/gltf's
// fixture) on a .glb mvfit wrote: 0 errors and 0 warnings (its validate.js).
void expect_valid_gltf(const std::string& glb) {
  if (g_node.empty() || contains(g_node, "NOTFOUND")) {
    std::fprintf(stderr, "node was not found when configuring: cannot run the glTF validator (apt install nodejs npm)\n");
    fail();
  }
  const Run r = mvfit::testing::run_tool(g_node, q(g_validator + "/validate.js") + " " + q(glb));
  std::printf("%s", r.out.c_str());
  assert_int_equal(r.rc, 0);
  assert_true(contains(r.out, ": 0 errors, 0 warnings"));
}

// Five cameras on a 5 m circle, 1.6 m high, looking at (0, 0.9, 0) (y up).
mvfit_rig* make_rig() {
  mvfit_camera_desc c[V];
  for (int v = 0; v < V; ++v) {
    mvfit_camera_desc_init(&c[v]);
    std::snprintf(c[v].name, sizeof c[v].name, "cam%d", v);
    c[v].width = 1920;
    c[v].height = 1080;
    c[v].fx = c[v].fy = 1300;
    c[v].cx = 960;
    c[v].cy = 540;
    const double a = 2 * M_PI * v / V + 0.2;
    const double ctr[3] = {5.0 * std::sin(a), 1.6, 5.0 * std::cos(a)};
    double z[3] = {-ctr[0], 0.9 - ctr[1], -ctr[2]}, n = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (double& e : z) e /= n;
    double x[3] = {-z[2], 0, z[0]};
    n = std::hypot(x[0], x[2]);
    x[0] /= n, x[2] /= n;
    const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (int i = 0; i < 3; ++i) c[v].rotation[i] = x[i], c[v].rotation[3 + i] = y[i], c[v].rotation[6 + i] = z[i];
    for (int r = 0; r < 3; ++r)
      c[v].translation[r] = -(c[v].rotation[3 * r] * ctr[0] + c[v].rotation[3 * r + 1] * ctr[1] +
                              c[v].rotation[3 * r + 2] * ctr[2]);
  }
  mvfit_rig* rig = nullptr;
  assert_int_equal(mvfit_rig_new(&rig, c, V), MVFIT_OK);
  return rig;
}

// Person p in frame f: persons 0 and 1 walk towards each other and pass 0.6 m
// apart, person 2 walks between them; limbs swinging, each its own shape.
void truth(int p, int f, double pose[72], double trans[3], double betas[10]) {
  for (int i = 0; i < 72; ++i) pose[i] = 0;
  const double s = std::sin(0.25 * f + p);
  static const double start[P][2] = {{-1.2, 0.3}, {1.2, -0.3}, {0.0, 1.4}};
  static const double vel[P][2] = {{0.06, 0.0}, {-0.06, 0.0}, {0.0, -0.03}};
  static const double heading[P] = {1.5708, -1.5708, 3.1416};
  pose[1] = heading[p];
  pose[3] = -0.4 * s, pose[6] = 0.4 * s, pose[12] = 0.3 + 0.3 * s, pose[15] = 0.3 - 0.3 * s;
  pose[3 * 16 + 2] = -1.1, pose[3 * 17 + 2] = 1.1, pose[3 * 16 + 1] = pose[3 * 17 + 1] = 0.3 * s;
  pose[3 * 18 + 1] = -0.4, pose[3 * 19 + 1] = 0.4;
  trans[0] = start[p][0] + vel[p][0] * f, trans[1] = 0, trans[2] = start[p][1] + vel[p][1] * f;
  for (int b = 0; b < 10; ++b) betas[b] = (p == 0 ? 0.8 : p == 1 ? -0.8 : 0.3) * std::sin(1.3 * b + 0.5);
}

void write_person(json& people, const std::vector<double>& xyc) {
  people.push_back({{"person_id", {-1}}, {"pose_keypoints_2d", xyc}});
}

// Writes <dir>/calib.toml and <dir>/keypoints/camN/camN_<frame>_keypoints.json
// with `people` bodies (and a false detection per view if `clutter`); truth
// keypoints [f][p] (K x 3, metres) into *truth_kp.
void make_capture(const std::string& dir, int people, bool clutter, std::vector<std::vector<std::vector<double>>>* truth_kp) {
  mvfit_model* model = nullptr;
  mvfit_layout* layout = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), MVFIT_OK);
  assert_int_equal(mvfit_layout_builtin(&layout, "BODY_25"), MVFIT_OK);
  mvfit_rig* rig = make_rig();
  fs::create_directories(dir);
  assert_int_equal(mvfit_rig_save(rig, (dir + "/calib.toml").c_str(), MVFIT_CALIB_AUTO), MVFIT_OK);
  std::mt19937 rng(1234 + people);
  std::normal_distribution<double> noise(0.0, 1.5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  truth_kp->assign(F, std::vector<std::vector<double>>(people, std::vector<double>(K * 3)));
  for (int f = 0; f < F; ++f) {
    for (int p = 0; p < people; ++p) {
      double pose[72], trans[3], betas[10];
      size_t n = 0;
      truth(p, f, pose, trans, betas);
      assert_int_equal(mvfit_layout_keypoints((*truth_kp)[f][p].data(), K * 3, &n, layout, model, betas, 10, pose, trans),
                       MVFIT_OK);
    }
    for (int v = 0; v < V; ++v) {
      std::vector<int> order;
      for (int p = 0; p < people; ++p) order.push_back(p);
      if (clutter) order.push_back(-1);
      std::shuffle(order.begin(), order.end(), rng);
      json list = json::array();
      for (int who : order) {
        std::vector<double> xyc(K * 3);
        if (who < 0) {  // a person-shaped cloud of random keypoints
          const double cx = 300 + 1300 * u(rng), cy = 200 + 600 * u(rng);
          for (int k = 0; k < K; ++k) xyc[3 * k] = cx + 150 * noise(rng) / 1.5, xyc[3 * k + 1] = cy + 250 * noise(rng) / 1.5, xyc[3 * k + 2] = 0.5;
        } else {
          double px[2 * K];
          assert_int_equal(mvfit_rig_project(px, nullptr, rig, static_cast<size_t>(v), (*truth_kp)[f][who].data(), K),
                           MVFIT_OK);
          for (int k = 0; k < K; ++k)
            xyc[3 * k] = px[2 * k] + noise(rng), xyc[3 * k + 1] = px[2 * k + 1] + noise(rng), xyc[3 * k + 2] = 0.9;
        }
        write_person(list, xyc);
      }
      const std::string cam = "cam" + std::to_string(v), folder = dir + "/keypoints/" + cam;
      fs::create_directories(folder);
      char name[64];
      std::snprintf(name, sizeof name, "/%s_%012d_keypoints.json", cam.c_str(), f);
      std::ofstream(folder + name) << json{{"version", 1.3}, {"people", list}}.dump();
    }
  }
  mvfit_rig_free(rig);
  mvfit_layout_free(layout);
  mvfit_model_free(model);
}

std::vector<std::vector<std::vector<double>>> g_truth;  // the three-person capture's truth [f][p][K*3]

std::string inputs(const std::string& dir) {
  return "--calib " + q(path(dir + "/calib.toml")) + " --keypoints " + q(path(dir + "/keypoints")) + " --layout BODY_25";
}

std::string frame_file(const std::string& dir, const char* what, int f) {
  char name[32];
  std::snprintf(name, sizeof name, "/%s/%06d.json", what, f);
  return dir + name;
}

// Mean distance (m) between K x 3 points, nulls skipped.
double mean_dist(const json& pts, const std::vector<double>& truth_kp) {
  double sum = 0;
  int n = 0;
  for (int k = 0; k < K; ++k) {
    if (pts[k][0].is_null()) continue;
    sum += std::sqrt(std::pow(pts[k][0].get<double>() - truth_kp[3 * k], 2) +
                     std::pow(pts[k][1].get<double>() - truth_kp[3 * k + 1], 2) +
                     std::pow(pts[k][2].get<double>() - truth_kp[3 * k + 2], 2));
    n++;
  }
  return n ? sum / n : 1e9;
}

// take.glb, the scene of everyone fitted, played back (tinygltf) against each
// person's frames/ (folder: id -> its output folder) over frames first..last-1:
// in every frame a person was fitted in, its joints in the scene are the fit's
// (frames/'s "joints", 0.1 um); it is hidden (skeleton scaled to nothing) before
// its first fitted frame and after its last, shown in between. Returns the worst
// joint error (m).
double check_scene(const std::string& out, const std::map<int, std::string>& folder, int first, int last, bool z_up) {
  mvfit::testing::GlbScene g;
  assert_true(g.load(out + "/take.glb"));
  assert_int_equal(g.m.skins.size(), folder.size());
  const Eigen::Matrix3d Rw = Eigen::AngleAxisd(z_up ? -M_PI / 2 : 0.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::map<int, std::vector<double>> extent;  // id -> per frame: the root joint's scale (norm of its 3x3)
  std::map<int, std::vector<bool>> fitted;
  double worst = 0;
  for (int f = first; f < last; ++f) {
    const std::vector<Eigen::Matrix4d> W = g.world((f - first) / 30.0);  // --fps' default
    for (const auto& [id, dir] : folder) {
      const int s = g.skin("person_" + std::to_string(id));
      assert_true(s >= 0);
      const auto& joints = g.m.skins[s].joints;
      extent[id].push_back(W[joints[0]].topLeftCorner<3, 3>().norm());
      const std::string fp = frame_file(dir, "frames", f);
      const json fr = fs::exists(fp) ? load(fp) : json::object();
      fitted[id].push_back(fr.value("fitted", false));
      if (!fitted[id].back()) continue;
      for (size_t k = 0; k < joints.size(); ++k) {
        const json& j = fr["joints"][k];
        const Eigen::Vector3d want = Rw * Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
        worst = std::max(worst, (W[joints[k]].topRightCorner<3, 1>() - want).norm());
      }
    }
  }
  for (const auto& [id, fit] : fitted) {
    const auto a = std::find(fit.begin(), fit.end(), true) - fit.begin();
    const auto b = fit.rend() - std::find(fit.rbegin(), fit.rend(), true);
    assert_true(a < b);  // fitted somewhere
    for (long f = 0; f < static_cast<long>(fit.size()); ++f) {
      if (f < a || f >= b) assert_true(extent[id][f] == 0.0);
      else assert_true(std::abs(extent[id][f] - std::sqrt(3.0)) < 1e-5);  // scale 1: shown
    }
  }
  return worst;
}

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("mvfit_cli_multi_");
  if (g_tmp.empty()) return -1;
  return 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

void test_three_people(void**) {
  make_capture(path("three"), P, true, &g_truth);
  const std::string out = path("fit3");
  Run r = run("fit " + inputs("three") + " --overlays 10 --out " + q(out));
  if (r.rc != 0) std::printf("%s\n", r.out.c_str());
  assert_int_equal(r.rc, 0);
  assert_true(contains(r.out, "people tracked: 3"));
  json sum = load(out + "/summary.json");
  assert_int_equal(sum["people"].size(), 3);
  std::map<int, std::string> folder;  // id -> its output folder
  for (const json& p : sum["people"]) {
    folder[p["id"].get<int>()] = out + "/" + p["folder"].get<std::string>();
    assert_int_equal(p["frames"].get<int>(), F);
    assert_int_equal(p["fitted"].get<int>(), F);
  }
  // One take.glb with everyone, no take per person.
  for (const auto& [id, dir] : folder) assert_true(dir == out + "/." || !fs::exists(dir + "/take.glb"));
  const double scene_err = check_scene(out, folder, 0, F, false);
  std::printf("three people: take.glb's joints within %.2g m of the fits\n", scene_err);
  // float32 storage: ~2e-7 m (test_glb_scene); 1e-5 m is the bound, far
  // below a wrong person, shape or frame (millimetres).
  assert_true(scene_err < 1e-5);
  expect_valid_gltf(out + "/take.glb");  // three skins, people hidden outside their frames
  assert_int_equal(sum["main_person"].get<int>(), sum["people"][0]["id"].get<int>());
  // Every frame: the three ids in keypoints3d/ and smpl/, each id always the
  // same true person (matched by its fitted keypoints), the fit within 12 mm.
  std::map<int, int> who;  // id -> true person
  double worst = 0, sum_err = 0;
  int n_err = 0;
  for (int f = 0; f < F; ++f) {
    json k3 = load(frame_file(out, "keypoints3d", f)), sm = load(frame_file(out, "smpl", f));
    assert_int_equal(k3.size(), 3);
    assert_int_equal(sm.size(), 3);
    std::set<int> ids;
    for (size_t i = 0; i < 3; ++i) {
      ids.insert(k3[i]["id"].get<int>());
      assert_int_equal(sm[i]["id"].get<int>(), k3[i]["id"].get<int>());  // both sorted by id
      assert_int_equal(sm[i]["poses"][0].size(), 72);
    }
    assert_int_equal(ids.size(), 3);
    for (const auto& [id, dir] : folder) {
      json fr = load(frame_file(dir, "frames", f));
      int best = -1;
      double bd = 1e9;
      for (int p = 0; p < P; ++p) {
        double d = mean_dist(fr["model_keypoints"], g_truth[f][p]);
        if (d < bd) bd = d, best = p;
      }
      if (!who.count(id)) who[id] = best;
      assert_int_equal(who[id], best);  // no identity switch
      worst = std::max(worst, bd);
      sum_err += bd, n_err++;
    }
  }
  std::set<int> persons;
  for (const auto& [id, p] : who) persons.insert(p);
  assert_int_equal(persons.size(), 3);
  std::printf("three people: mean keypoint error %.1f mm, worst frame %.1f mm\n", 1e3 * sum_err / n_err, 1e3 * worst);
  // Refined takes of 1.5 px noise: 3.6 mm on average, 5.0 mm in the worst
  // frame when written (test_multi_capi: 4.0-4.8 at 2 px); the margin is for
  // solver changes, a swapped or merged person would be > 100 mm.
  assert_true(sum_err / n_err < 0.005);
  assert_true(worst < 0.008);

  // Overlays: everyone in one image, each in its id's colour (ids 0, 1, 2:
  // light blue, orange, green; flat shading keeps the hue).
  const std::string png = out + "/overlays/000010_cam0.png";
  assert_true(fs::exists(png));
  png_image pi{};
  pi.version = PNG_IMAGE_VERSION;
  assert_true(png_image_begin_read_from_file(&pi, png.c_str()) != 0);
  pi.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(pi));
  assert_true(png_image_finish_read(&pi, nullptr, px.data(), 0, nullptr) != 0);
  long blue = 0, orange = 0, green = 0;
  for (size_t i = 0; i + 2 < px.size(); i += 3) {
    const int R = px[i], G = px[i + 1], B = px[i + 2];
    if (B > R + 50 && B > G + 20) blue++;
    if (R > B + 80 && R > G + 30 && G > B + 30) orange++;
    if (G > R + 50 && G > B + 50) green++;
  }
  std::printf("overlay pixels: blue %ld, orange %ld, green %ld\n", blue, orange, green);
  assert_true(blue > 2000 && orange > 2000 && green > 2000);  // a body covers ~10^4 px here
}

void test_one_person_of_three(void**) {
  const json sum0 = load(path("fit3/summary.json"));
  const int id = sum0["people"][1]["id"].get<int>();
  const std::string out = path("one");
  Run r = run("fit " + inputs("three") + " --person " + std::to_string(id) + " --no-refine --out " + q(out));
  if (r.rc != 0) std::printf("%s\n", r.out.c_str());
  assert_int_equal(r.rc, 0);
  json sum = load(out + "/summary.json");
  assert_int_equal(sum["people"].size(), 1);
  assert_int_equal(sum["people"][0]["id"].get<int>(), id);
  assert_int_equal(sum["main_person"].get<int>(), id);
  assert_false(fs::exists(out + "/people"));
  json k3 = load(frame_file(out, "keypoints3d", 5));
  assert_int_equal(k3.size(), 1);
  assert_int_equal(k3[0]["id"].get<int>(), id);

  r = run("fit " + inputs("three") + " --max-people 2 --no-refine --no-glb --out " + q(path("two")));
  assert_int_equal(r.rc, 0);
  assert_int_equal(load(path("two/summary.json"))["people"].size(), 2);
  assert_int_equal(load(frame_file(path("two"), "smpl", 12)).size(), 2);

  // Two frames: no track lives the 3 frames its id needs; the single-person
  // path fits the person consistent across views instead of failing.
  r = run("fit " + inputs("three") + " --frames 0:2 --no-glb --out " + q(path("short")));
  assert_int_equal(r.rc, 0);
  assert_true(contains(r.out, "nobody tracked long enough"));
  assert_int_equal(load(path("short/summary.json"))["fitted"].get<int>(), 2);
  assert_int_equal(load(frame_file(path("short"), "smpl", 1))[0]["id"].get<int>(), 0);

  r = run("fit " + inputs("three") + " --person 7 --out " + q(path("none")));
  assert_int_equal(r.rc, 3);
  assert_true(contains(r.out, "--person 7: no such person"));
  assert_false(fs::exists(path("none")));
  r = run("fit " + inputs("three") + " --person x1 --out " + q(path("none")));
  assert_int_equal(r.rc, 2);
  assert_false(fs::exists(path("none")));
  // --max-people has nothing to cap on the single-person path: refused, not ignored.
  r = run("fit " + inputs("three") + " --person auto --max-people 2 --out " + q(path("none")));
  assert_int_equal(r.rc, 2);
  assert_true(contains(r.out, "--max-people applies when people are tracked"));
  assert_false(fs::exists(path("none")));
}

bool same_file(const std::string& a, const std::string& b) {
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
  return !sa.empty() && sa == sb;
}

// One person, nothing else: `fit` (every person) writes what --person auto writes.
void test_single_person_unchanged(void**) {
  std::vector<std::vector<std::vector<double>>> t;
  make_capture(path("single"), 1, false, &t);
  Run a = run("fit " + inputs("single") + " --person auto --out " + q(path("s_auto")));
  Run b = run("fit " + inputs("single") + " --out " + q(path("s_all")));
  assert_int_equal(a.rc, 0);
  assert_int_equal(b.rc, 0);
  for (int f = 0; f < F; f += 7) {
    assert_true(same_file(frame_file(path("s_auto"), "smpl", f), frame_file(path("s_all"), "smpl", f)));
    assert_true(same_file(frame_file(path("s_auto"), "keypoints3d", f), frame_file(path("s_all"), "keypoints3d", f)));
    assert_int_equal(load(frame_file(path("s_all"), "smpl", f))[0]["id"].get<int>(), 0);
  }
  assert_true(same_file(path("s_auto/take.glb"), path("s_all/take.glb")));
  json sum = load(path("s_all/summary.json"));
  assert_int_equal(sum["people"].size(), 1);
  assert_int_equal(sum["people"][0]["id"].get<int>(), 0);
  assert_true(mean_dist(load(frame_file(path("s_all"), "frames", 9))["model_keypoints"], t[9][0]) < 0.008);
}

std::set<std::string> files_under(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

// A second detection in one view of one frame makes the one-person run that
// `fit` starts while reading stop and start over with tracking - also when it
// is the last frame, after the other frames were fitted (and, without the
// take refinement, written): the result is the tracking path's, with the same
// files as when the crowded frame comes first (nothing of the stopped run left).
void test_crowded_frame_late(void**) {
  for (const char* late_or_early : {"late", "early"}) {
    const std::string dir = path(std::string("crowd_") + late_or_early);
    fs::remove_all(dir);
    fs::copy(path("single"), dir, fs::copy_options::recursive);
    char name[64];
    const int f = std::string(late_or_early) == "late" ? F - 1 : 0;
    std::snprintf(name, sizeof name, "/keypoints/cam2/cam2_%012d_keypoints.json", f);
    json j = load(dir + name);
    json other = j["people"][0];
    for (size_t k = 0; k < other["pose_keypoints_2d"].size(); k += 3) other["pose_keypoints_2d"][k] = 1900.0;
    j["people"].push_back(other);
    std::ofstream(dir + name) << j.dump();
  }
  for (const char* extra : {"", " --no-refine"}) {
    Run late = run("fit " + inputs("crowd_late") + extra + " --out " + q(path("c_late")) + " --force");
    Run early = run("fit " + inputs("crowd_early") + extra + " --out " + q(path("c_early")) + " --force");
    assert_int_equal(late.rc, 0);
    assert_int_equal(early.rc, 0);
    assert_true(contains(late.out, "people tracked"));
    assert_false(contains(late.out, "people: 1"));
    assert_true(files_under(path("c_late")) == files_under(path("c_early")));
    json sum = load(path("c_late/summary.json"));
    assert_true(sum["people"].size() >= 1);
    assert_int_equal(sum["people"][0]["fitted"].get<int>(), F);
  }
}

void strip_times(json& j) {
  if (j.is_object()) {
    j.erase("time_ms");
    for (auto& [k, v] : j.items()) strip_times(v);
  } else if (j.is_array()) {
    for (json& v : j) strip_times(v);
  }
}

// The Pose2Sim demo's bystander (some frames, two cameras) is tracked as its own
// person and does not disturb the main person: every file of the main person
// is what --person auto writes.
void test_pose2sim_bystander(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo/calibration/Calib_qualisys.toml");
  const std::string root = std::string(MVFIT_SHARED_DATA) + "/pose2sim-demo";
  const std::string in = "--calib " + q(root + "/calibration/Calib_qualisys.toml") + " --keypoints " +
                         q(root + "/S00_P00_T01_BalancingTrial/pose") + " --layout BODY_25B --frames 0:30";
  Run a = run("fit " + in + " --person auto --out " + q(path("p_auto")));
  Run b = run("fit " + in + " --out " + q(path("p_all")));
  if (b.rc != 0) std::printf("%s\n", b.out.c_str());
  assert_int_equal(a.rc, 0);
  assert_int_equal(b.rc, 0);
  json sum = load(path("p_all/summary.json"));
  assert_int_equal(sum["people"].size(), 2);
  const int main_id = sum["main_person"].get<int>(), other = sum["people"][1]["id"].get<int>();
  assert_false(fs::exists(path("p_all/people/" + std::to_string(other) + "/take.glb")));  // in the scene
  for (int f = 0; f < 30; ++f) {
    json fa = load(frame_file(path("p_auto"), "frames", f)), fb = load(frame_file(path("p_all"), "frames", f));
    strip_times(fa), strip_times(fb);
    assert_true(fa == fb);  // every number but the stages' wall times
    json sa = load(frame_file(path("p_auto"), "smpl", f)), sm = load(frame_file(path("p_all"), "smpl", f));
    bool found = false;
    for (const json& p : sm)
      if (p["id"].get<int>() == main_id) {
        json x = p;
        x["id"] = 0;
        assert_true(x == sa[0]);
        found = true;
      }
    assert_true(found);
  }
  // take.glb holds both; the main person's joints in it are its fit's, which
  // are --person auto's (above); Qualisys' world is Z-up.
  std::map<int, std::string> folder;
  for (const json& p : sum["people"]) folder[p["id"].get<int>()] = path("p_all/" + p["folder"].get<std::string>());
  const double err = check_scene(path("p_all"), folder, 0, 30, true);
  std::printf("pose2sim: take.glb's joints within %.2g m of the fits\n", err);
  expect_valid_gltf(path("p_all/take.glb"));  // a bystander in some frames only
  assert_true(err < 1e-5);
}

// Shelf: BODY_25 keypoint of each of Shelf's 12 limb joints (README order).
const int kShelfBody25[12] = {11, 10, 9, 12, 13, 14, 4, 3, 2, 5, 6, 7};
const int kLimbs[8][2] = {{0, 1}, {1, 2}, {3, 4}, {4, 5}, {6, 7}, {7, 8}, {9, 10}, {10, 11}};

void test_shelf(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("shelf/ground_truth.json");
  const std::string root = std::string(MVFIT_SHARED_DATA) + "/shelf", out = path("shelf");
  // Frames 200-299: actor 1 is annotated in 221-293 only, actors 0 and 2 throughout.
  const int first = 200, last = 300;
  Run r = run("fit --calib " + q(root + "/calibration.toml") + " --keypoints " + q(root + "/keypoints") +
              " --layout BODY_25 --frames " + std::to_string(first) + ":" + std::to_string(last) + " --out " + q(out));
  if (r.rc != 0) std::printf("%s\n", r.out.c_str());
  assert_int_equal(r.rc, 0);
  json gt = load(root + "/ground_truth.json");
  json sum = load(out + "/summary.json");
  std::map<int, std::string> folder;
  for (const json& p : sum["people"]) folder[p["id"].get<int>()] = out + "/" + p["folder"].get<std::string>();
  // Actor 1 is in some frames only: the scene shows each person in its own
  // frames, with the fit's joints (Shelf's world is Z-up).
  const double scene_err = check_scene(out, folder, first, last, true);
  std::printf("shelf: %zu people in take.glb, joints within %.2g m of the fits\n", folder.size(), scene_err);
  expect_valid_gltf(out + "/take.glb");  // people entering and leaving
  assert_true(scene_err < 1e-5);
  for (int actor = 0; actor < 3; ++actor) {
    int id0 = -1, switches = 0, limbs = 0, correct = 0, annotated = 0;
    for (int f = first; f < last; ++f) {
      const json& a = gt["frames"][f];
      if (!a.contains(std::to_string(actor))) continue;
      const json& g = a[std::to_string(actor)];
      annotated++;
      // The fitted person nearest the actor's limb joints.
      int best = -1;
      double bd = 1e9;
      json bk;
      for (const auto& [id, dir] : folder) {
        const std::string fp = frame_file(dir, "frames", f);
        if (!fs::exists(fp)) continue;
        json fr = load(fp);
        if (!fr.value("fitted", true)) continue;
        const json& mk = fr["model_keypoints"];
        double d = 0;
        for (int j = 0; j < 12; ++j)
          for (int c = 0; c < 3; ++c) d += std::pow(mk[kShelfBody25[j]][c].get<double>() - g[j][c].get<double>(), 2) / 12;
        if (d < bd) bd = d, best = id, bk = mk;
      }
      if (best < 0 || std::sqrt(bd) > 0.5) {  // nobody there: every limb wrong
        limbs += 8;
        continue;
      }
      if (id0 < 0) id0 = best;
      if (best != id0) switches++, id0 = best;
      for (const auto& l : kLimbs) {
        auto err = [&](int j) {
          double s = 0;
          for (int c = 0; c < 3; ++c) s += std::pow(bk[kShelfBody25[j]][c].get<double>() - g[j][c].get<double>(), 2);
          return std::sqrt(s);
        };
        double len = 0;
        for (int c = 0; c < 3; ++c) len += std::pow(g[l[0]][c].get<double>() - g[l[1]][c].get<double>(), 2);
        limbs++;
        if (0.5 * (err(l[0]) + err(l[1])) <= 0.5 * std::sqrt(len)) correct++;
      }
    }
    const double pcp = 100.0 * correct / std::max(limbs, 1);
    std::printf("shelf actor %d: %d annotated frames, id %d, %d switches, arm+leg PCP %.1f\n", actor, annotated, id0,
                switches, pcp);
    assert_true(annotated > 0);
    assert_int_equal(switches, 0);
    // Arms and legs here: 99.4 / 93.2 / 100 % when written (bench_shelf's
    // tracked fits: 94.3-99.4 % over all 10 limbs and 301 frames); actor 1's
    // 296 limbs leave a margin of about 9. A lost or swapped actor scores < 50.
    assert_true(pcp >= 90.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: test_cli_multi PATH_TO_MVFIT NODE VALIDATOR_DIR\n");
    return 2;
  }
  g_bin = argv[1];
  g_node = argv[2];
  g_validator = argv[3];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_three_people),
      cmocka_unit_test(test_one_person_of_three),
      cmocka_unit_test(test_single_person_unchanged),
      cmocka_unit_test(test_crowded_frame_late),
      cmocka_unit_test(test_pose2sim_bystander),
      cmocka_unit_test(test_shelf),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, setup, teardown));
}
