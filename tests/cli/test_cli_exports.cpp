// `mvfit fit`'s take files and report, checked against its own per-frame JSON
// (frames/*.json: the fitted joints, keypoints and parameters) with readers and
// arithmetic that share no code with the tool:
//  - take.bvh, re-read by an independent parser posing its own skeleton
//    (tests/export/bvh_reader.hpp), reproduces every fitted frame's joints to
//    1 mm (the bound; the file keeps 1e-6 cm); a skipped frame inside
//    the take holds the previous pose;
//  - take.trc, re-read under OpenSim's rules, reproduces the fitted keypoints to
//    0.1 mm (the file keeps 1e-7 m), and its virtual markers are the posed
//    mesh's vertices; csv/ holds the same numbers;
//  - report_frames.csv's per-camera reprojection errors are recomputed here
//    from the fitted keypoints, the calibration and the input detections (to
//    1e-3 px), report_keypoints.csv's per-keypoint errors from frames/*.json,
//    and the skipped frame is named with its reason in both the CSV and the
//    page;
//  - results do not depend on the number of threads;
//  - bad export requests fail with a message in the user's words.
#include <mvfit/mvfit.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "cli/cli_run.hpp"
#include "export/bvh_reader.hpp"
#include "export/trc_reader.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using mvfit::testing::contains;
using mvfit::testing::Run;

namespace {

std::string g_bin, g_tmp;
const long kFrames = 45;   // demo --seconds 0.5 at 30 fps: three motions of 15 frames
const long kSkipped = 20;  // its detections removed from three of the four views

Run run(const std::string& args) { return mvfit::testing::run_tool(g_bin, args); }
std::string cap() { return g_tmp + "/cap/input"; }
std::string inputs() {
  return "--calib '" + cap() + "/calibration.toml' --keypoints '" + cap() + "/keypoints' --layout BODY_25";
}
json frame_json(const std::string& out, long f) {
  char n[32];
  std::snprintf(n, sizeof n, "/frames/%06ld.json", f);
  return mvfit::testing::load_json(out + n);
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  assert_true(in.good());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) cells.push_back(cell), cell.clear();
      else cell += c;
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

double num(const std::string& s) { return s.empty() ? NAN : std::stod(s); }
double dist(const double* a, const double* b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The demo world is Z-up: take.bvh is turned Y-up as (x, y, z) -> (x, z, -y),
// take.trc as OpenSim's (y, z, x) (include/mvfit/export.h).
void bvh_axes(const double* w, double* o) { o[0] = w[0], o[1] = w[2], o[2] = -w[1]; }
void trc_axes(const double* w, double* o) { o[0] = w[1], o[1] = w[2], o[2] = w[0]; }

const std::string& exports_out() {
  static const std::string out = g_tmp + "/all";
  return out;
}

void test_bvh_reproduces_fitted_joints(void**) {
  const std::string out = exports_out();
  const bvhtest::Bvh b = bvhtest::read_bvh(out + "/take.bvh");
  assert_int_equal(b.frames, kFrames);  // the skipped frame is held, not dropped
  assert_true(std::abs(b.frame_time - 1.0 / 30) < 1e-7);
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  double worst = 0;
  for (long f = 0; f < kFrames; ++f) {
    const json j = frame_json(out, f == kSkipped ? f - 1 : f);
    assert_true(j["fitted"].get<bool>());
    const auto got = b.pose(static_cast<int>(f));
    for (int k = 0; k < 24; ++k) {
      const char* name = nullptr;
      assert_int_equal(mvfit_model_joint_name(model, k, &name), 0);
      const int i = b.find(name);
      assert_true(i >= 0);
      double w[3], want[3], have[3];
      for (int c = 0; c < 3; ++c) w[c] = j["joints"][k][c].get<double>();
      bvh_axes(w, want);
      for (int c = 0; c < 3; ++c) have[c] = got[static_cast<size_t>(i)][c] / 100.0;  // cm (the default)
      worst = std::max(worst, dist(want, have));
    }
  }
  mvfit_model_free(model);
  std::printf("take.bvh against frames/*.json joints: worst %.2e m\n", worst);
  assert_true(worst < 1e-3);
}

void test_trc_csv_and_markers(void**) {
  const std::string out = exports_out();
  const trctest::Trc t = trctest::read_trc(out + "/take.trc");
  assert_int_equal(t.markers.size(), 25 + 2);  // BODY_25 and the two markers
  assert_string_equal(t.markers[25].c_str(), "RASI");
  assert_int_equal(t.frame.size(), kFrames - 1);  // fitted frames only
  const auto kp_csv = read_csv(out + "/csv/keypoints.csv");
  const auto mk_csv = read_csv(out + "/csv/markers.csv");
  const auto tri_csv = read_csv(out + "/csv/triangulated.csv");
  assert_int_equal(kp_csv.size(), kFrames);  // header + fitted frames
  assert_int_equal(tri_csv.size(), kFrames + 1);  // every frame
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  const int nv = mvfit_model_num_vertices(model);
  std::vector<double> verts(3 * static_cast<size_t>(nv));
  double worst_trc = 0, worst_csv = 0, worst_marker = 0, worst_tri = 0;
  for (size_t row = 0; row < t.frame.size(); ++row) {
    const long f = t.frame[row];
    assert_true(f != kSkipped);
    const json j = frame_json(out, f);
    assert_int_equal(std::stol(kp_csv[row + 1][0]), f);
    for (int k = 0; k < 25; ++k) {
      double w[3], want[3];
      for (int c = 0; c < 3; ++c) w[c] = j["model_keypoints"][k][c].get<double>();
      trc_axes(w, want);
      worst_trc = std::max(worst_trc, dist(want, &t.data[row][3 * static_cast<size_t>(k)]));
      double c3[3];
      for (int c = 0; c < 3; ++c) c3[c] = num(kp_csv[row + 1][2 + 3 * static_cast<size_t>(k) + c]);
      worst_csv = std::max(worst_csv, dist(w, c3));  // CSV keeps the world's axes
    }
    // Markers: vertex 10 and 2000 of the posed full mesh.
    std::vector<double> betas = j["betas"].get<std::vector<double>>();
    std::vector<double> pose = j["pose"].get<std::vector<double>>(), trans = j["trans"].get<std::vector<double>>();
    assert_int_equal(mvfit_model_forward(model, betas.data(), betas.size(), pose.data(), trans.data(), verts.data(),
                                         verts.size(), nullptr, 0),
                     0);
    const int ids[2] = {10, 2000};
    for (int m = 0; m < 2; ++m) {
      double want[3], c3[3];
      trc_axes(&verts[3 * static_cast<size_t>(ids[m])], want);
      worst_marker = std::max(worst_marker, dist(want, &t.data[row][3 * (25 + static_cast<size_t>(m))]));
      for (int c = 0; c < 3; ++c) c3[c] = num(mk_csv[row + 1][2 + 3 * static_cast<size_t>(m) + c]);
      worst_marker = std::max(worst_marker, dist(&verts[3 * static_cast<size_t>(ids[m])], c3));
    }
  }
  for (long f = 0; f < kFrames; ++f) {  // the triangulation of every frame, skipped ones too
    const json j = frame_json(out, f);
    assert_int_equal(std::stol(tri_csv[static_cast<size_t>(f) + 1][0]), f);
    for (int k = 0; k < 25; ++k) {
      if (j["keypoints3d"][k]["status"] != "ok") {
        assert_true(tri_csv[static_cast<size_t>(f) + 1][2 + 3 * static_cast<size_t>(k)].empty());
        continue;
      }
      double w[3], c3[3];
      for (int c = 0; c < 3; ++c) {
        w[c] = j["keypoints3d"][k]["position"][c].get<double>();
        c3[c] = num(tri_csv[static_cast<size_t>(f) + 1][2 + 3 * static_cast<size_t>(k) + c]);
      }
      worst_tri = std::max(worst_tri, dist(w, c3));
    }
  }
  mvfit_model_free(model);
  std::printf("take.trc %.1e m, csv %.1e m, markers %.1e m, triangulated.csv %.1e m\n", worst_trc, worst_csv,
              worst_marker, worst_tri);
  assert_true(worst_trc < 1e-4);
  assert_true(worst_csv < 1e-4);
  assert_true(worst_marker < 1e-4);
  assert_true(worst_tri < 1e-4);
}

// The input detections of camera `cam` in frame f: [25][x, y, c].
std::vector<double> detections(const std::string& cam, long f) {
  char n[64];
  std::snprintf(n, sizeof n, "_%012ld_keypoints.json", f);
  const json j = mvfit::testing::load_json(cap() + "/keypoints/" + cam + "/" + cam + n);
  if (j["people"].empty()) return std::vector<double>(75, 0.0);
  return j["people"][0]["pose_keypoints_2d"].get<std::vector<double>>();
}

void test_report_numbers(void**) {
  const std::string out = exports_out();
  const auto rows = read_csv(out + "/report_frames.csv");
  assert_int_equal(rows.size(), kFrames + 1);
  const auto& head = rows[0];
  mvfit_rig* rig = nullptr;
  assert_int_equal(mvfit_rig_load(&rig, (cap() + "/calibration.toml").c_str()), 0);
  const std::vector<std::string> cams{"cam_01", "cam_02", "cam_03", "cam_04"};
  double worst = 0;
  for (long f = 0; f < kFrames; ++f) {
    const auto& r = rows[static_cast<size_t>(f) + 1];
    assert_int_equal(std::stol(r[0]), f);
    if (f == kSkipped) {
      assert_string_equal(r[1].c_str(), "0");
      assert_true(contains(r[2], "keypoints triangulated"));
      continue;
    }
    assert_string_equal(r[1].c_str(), "1");
    const json j = frame_json(out, f);
    std::vector<double> pts;
    for (int k = 0; k < 25; ++k)
      for (int c = 0; c < 3; ++c) pts.push_back(j["model_keypoints"][k][c].get<double>());
    std::vector<double> all;
    for (size_t v = 0; v < cams.size(); ++v) {
      assert_string_equal(head[5 + v].c_str(), ("reproj_px_" + cams[v]).c_str());
      size_t idx = 0;
      assert_int_equal(mvfit_rig_find_camera(&idx, rig, cams[v].c_str()), 0);
      std::vector<double> px(50);
      assert_int_equal(mvfit_rig_project(px.data(), nullptr, rig, idx, pts.data(), 25), 0);
      const std::vector<double> d = detections(cams[v], f);
      std::vector<double> e;
      for (int k = 0; k < 25; ++k)
        if (d[3 * k + 2] >= 0.3) e.push_back(std::hypot(px[2 * k] - d[3 * k], px[2 * k + 1] - d[3 * k + 1]));
      all.insert(all.end(), e.begin(), e.end());
      worst = std::max(worst, std::abs(median(e) - num(r[5 + v])));
    }
    worst = std::max(worst, std::abs(median(all) - num(r[4])));
  }
  mvfit_rig_free(rig);
  std::printf("report_frames.csv against recomputed reprojection: worst %.1e px\n", worst);
  assert_true(worst < 2e-3);  // the CSV keeps 1e-3 px; the JSON keypoints 1e-7 m

  // Per keypoint: mean |fitted - triangulated| over the frames with both.
  const auto kp = read_csv(out + "/report_keypoints.csv");
  assert_int_equal(kp.size(), 26);
  double worst_mm = 0;
  for (int k = 0; k < 25; ++k) {
    double sum = 0;
    long n = 0;
    for (long f = 0; f < kFrames; ++f) {
      if (f == kSkipped) continue;
      const json j = frame_json(out, f);
      if (j["keypoints3d"][k]["status"] != "ok") continue;
      double a[3], b[3];
      for (int c = 0; c < 3; ++c)
        a[c] = j["model_keypoints"][k][c].get<double>(), b[c] = j["keypoints3d"][k]["position"][c].get<double>();
      sum += 1000 * dist(a, b), ++n;
    }
    assert_int_equal(std::stol(kp[static_cast<size_t>(k) + 1][2]), n);
    worst_mm = std::max(worst_mm, std::abs(sum / static_cast<double>(n) - num(kp[static_cast<size_t>(k) + 1][3])));
  }
  assert_true(worst_mm < 2e-3);

  std::ifstream in(out + "/report.html");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string h = ss.str();
  for (const char* s : {"<svg", "Reprojection error per camera", "Error per keypoint", "cam_04", "Skipped frames",
                        "keypoints triangulated"})
    assert_true(contains(h, s));
  assert_false(contains(h, "<script"));
}

// Chunked parallel fits: the same results on one thread as on two.
void test_threads_do_not_change_results(void**) {
  for (const char* t : {"1", "2"}) {
    Run r = run("fit " + inputs() + " --no-refine --export none --no-report --threads " + t + " --out '" + g_tmp +
                "/t" + t + "'");
    assert_int_equal(r.rc, 0);
  }
  for (long f = 0; f < kFrames; ++f) {
    if (f == kSkipped) continue;
    json a = frame_json(g_tmp + "/t1", f), b = frame_json(g_tmp + "/t2", f);
    a["diagnostics"]["stages"] = b["diagnostics"]["stages"] = nullptr;  // they hold timings
    assert_true(a == b);
  }
  assert_false(fs::exists(g_tmp + "/t1/report.html"));
  assert_false(fs::exists(g_tmp + "/t1/take.glb"));
}

void test_bad_exports(void**) {
  struct Bad {
    std::string args, needle;
    int rc;  // 2: the command line, 3: an input file
  };
  const std::vector<Bad> bad = {
      {"--export glb,bhv", "did you mean 'bvh'", 2},
      {"--export fbx", "unknown export 'fbx'", 2},
      {"--markers '" + g_tmp + "/none.json'", "--markers " + g_tmp + "/none.json: no such file", 3},
      {"--markers '" + g_tmp + "/cap/input/calibration.toml'", "--markers", 3},
      {"--bvh-units km", "--bvh-units", 2},
      {"--trc-units cm", "--trc-units", 2},
  };
  for (const auto& b : bad) {
    Run r = run("fit " + inputs() + " " + b.args + " --out '" + g_tmp + "/bad'");
    if (!contains(r.out, b.needle)) std::printf("%s -> %s\n", b.args.c_str(), r.out.c_str());
    assert_int_equal(r.rc, b.rc);
    assert_true(contains(r.out, b.needle));
    assert_false(contains(r.out, "mvfit_"));
    assert_false(fs::exists(g_tmp + "/bad"));
  }
  // triangulate --csv: the triangulation alone.
  Run r = run("triangulate " + inputs() + " --csv --out '" + g_tmp + "/tri'");
  assert_int_equal(r.rc, 0);
  assert_int_equal(read_csv(g_tmp + "/tri/csv/triangulated.csv").size(), kFrames + 1);
  assert_true(fs::exists(g_tmp + "/tri/report.html"));
}

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("cli_exports_");
  if (g_tmp.empty()) return -1;
  Run r = run("demo --capture-only --seconds 0.5 --fps 30 --out '" + g_tmp + "/cap'");
  if (r.rc != 0) return std::printf("%s\n", r.out.c_str()), -1;
  for (const char* cam : {"cam_02", "cam_03", "cam_04"}) {
    char n[128];
    std::snprintf(n, sizeof n, "/keypoints/%s/%s_%012ld_keypoints.json", cam, cam, kSkipped);
    std::ofstream(cap() + n) << "{\"people\": []}";
  }
  const int nv = [] {
    mvfit_model* m = nullptr;
    mvfit_model_new_default(&m);
    const int n = mvfit_model_num_vertices(m);
    mvfit_model_free(m);
    return n;
  }();
  std::ofstream(g_tmp + "/markers.json")
      << "{\"format\": \"mvfit-markers-1\", \"num_vertices\": " << nv
      << ", \"markers\": [{\"name\": \"RASI\", \"vertex\": 10}, {\"name\": \"C7\", \"vertex\": 2000}]}";
  r = run("fit " + inputs() + " --bvh --trc --csv --markers '" + g_tmp + "/markers.json' --out '" + exports_out() +
          "'");
  if (r.rc != 0) return std::printf("%s\n", r.out.c_str()), -1;
  return 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: test_cli_exports PATH_TO_MVFIT\n");
    return 2;
  }
  g_bin = argv[1];
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bvh_reproduces_fitted_joints),
      cmocka_unit_test(test_trc_csv_and_markers),
      cmocka_unit_test(test_report_numbers),
      cmocka_unit_test(test_threads_do_not_change_results),
      cmocka_unit_test(test_bad_exports),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
