// `mvfit offsets learn` and `mvfit fit --offsets` end to end: offsets planted in
// ground truth built from a generated fit are learned back (JSON and CSV
// truth), `fit --offsets` moves exactly the mapped joints and keypoints by
// them, and every bad ground-truth file, map or argument fails with its exit
// code and a message naming the problem.
#include <mvfit/mvfit.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "cli/cli_run.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using mvfit::testing::contains;
using mvfit::testing::Run;

namespace {

std::string g_bin, g_tmp;

Run run(const std::string& args) { return mvfit::testing::run_tool(g_bin, args); }
json load(const std::string& path) { return mvfit::testing::load_json(path); }
std::string q(const std::string& p) { return "'" + p + "'"; }
std::string path(const std::string& rel) { return g_tmp + "/" + rel; }
std::string inputs(const char* layout = "BODY_25") {
  return "--calib " + q(path("demo/input/calibration.toml")) + " --keypoints " + q(path("demo/input/keypoints")) +
         " --layout " + layout;
}

void write(const std::string& rel, const std::string& text) {
  std::ofstream f(path(rel));
  f << text;
  assert_true(f.good());
}

// The planted offsets: in the pelvis frame (left hip, MidHip) and in the left
// hip's frame (left knee).
const double kHip[3] = {0.03, -0.05, 0.01}, kKnee[3] = {-0.01, 0.02, 0.04}, kMidHip[3] = {0.0, -0.09, 0.02};

struct Frame {
  long number;
  std::vector<double> pose, joints, kp;
};

std::vector<Frame> read_frames(const std::string& dir) {
  std::vector<Frame> out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir + "/frames")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    json f = load(p.string());
    Frame fr{f["frame"].get<long>(), f["pose"].get<std::vector<double>>(), {}, {}};
    for (const auto& j : f["joints"]) fr.joints.insert(fr.joints.end(), j.begin(), j.end());
    for (const auto& k : f["model_keypoints"]) fr.kp.insert(fr.kp.end(), k.begin(), k.end());
    out.push_back(fr);
  }
  return out;
}

void rot(double* out, const double* R, const double* v) {
  for (int i = 0; i < 3; ++i) out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

// The world displacements of the three planted offsets in a frame.
void planted_world(const Frame& f, double hip[3], double knee[3], double midhip[3]) {
  double R0[9], R1[9], G1[9];
  assert_int_equal(mvfit_rotation_to_matrix(R0, &f.pose[0]), 0);
  assert_int_equal(mvfit_rotation_to_matrix(R1, &f.pose[3]), 0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      G1[3 * i + j] = 0;
      for (int k = 0; k < 3; ++k) G1[3 * i + j] += R0[3 * i + k] * R1[3 * k + j];
    }
  rot(hip, R0, kHip);
  rot(knee, G1, kKnee);
  rot(midhip, R0, kMidHip);
}

// Ground truth from the fit of the demo: joints and keypoints moved by the
// planted offsets (JSON and the same rows as CSV), a two-person file, a map.
void write_truth(const std::vector<Frame>& frames) {
  json doc{{"joints", {"hip_l", "knee_l", "midhip", "pelvis"}}, {"units", "m"}, {"frames", json::array()}};
  json two = doc;
  std::string csv = "# units: m\nframe,joint,x,y,z\n";
  for (const Frame& f : frames) {
    double h[3], k[3], m[3];
    planted_world(f, h, k, m);
    json rows = json::array();
    const char* names[3] = {"hip_l", "knee_l", "midhip"};
    const double* base[3] = {&f.joints[3 * 1], &f.joints[3 * 4], &f.kp[3 * 8]};
    const double* add[3] = {h, k, m};
    for (int e = 0; e < 3; ++e) {
      json r = {base[e][0] + add[e][0], base[e][1] + add[e][1], base[e][2] + add[e][2]};
      rows.push_back(r);
      char line[256];
      std::snprintf(line, sizeof line, "%ld,%s,%.17g,%.17g,%.17g\n", f.number, names[e], r[0].get<double>(),
                    r[1].get<double>(), r[2].get<double>());
      csv += line;
    }
    rows.push_back(nullptr);  // the pelvis is not annotated in the JSON (the CSV has it)
    char line[256];
    std::snprintf(line, sizeof line, "%ld,pelvis,%.17g,%.17g,%.17g\n", f.number, 0.5 * (f.joints[3] + f.joints[6]),
                  0.5 * (f.joints[4] + f.joints[7]), 0.5 * (f.joints[5] + f.joints[8]));
    csv += line;
    doc["frames"].push_back({{"0", rows}});
    two["frames"].push_back({{"0", rows}, {"1", rows}});
  }
  write("truth.json", doc.dump());
  write("truth.csv", csv);
  write("two.json", two.dump());
  write("map.json", R"({"format": "mvfit-joint-map-1", "joints": [
      {"truth": "hip_l", "point": "joint:left_hip"}, {"truth": "knee_l", "point": "joint:left_knee"},
      {"truth": "midhip", "point": "keypoint:MidHip"}, {"truth": "pelvis", "midpoint": ["joint:left_hip", "joint:right_hip"]}]})");
}

int setup(void**) {
  g_tmp = mvfit::testing::make_temp_dir("mvfit_cli_offsets_");
  if (g_tmp.empty()) return -1;
  Run r = run("demo --out " + q(path("demo")) + " --seconds 0.4 --rate 15 --seed 3 --no-glb");
  if (r.rc != 0) return std::fprintf(stderr, "demo failed:\n%s\n", r.out.c_str()), -1;
  r = run("fit " + inputs() + " --no-glb --out " + q(path("fit0")));
  if (r.rc != 0) return std::fprintf(stderr, "fit failed:\n%s\n", r.out.c_str()), -1;
  write_truth(read_frames(path("fit0")));
  return 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(g_tmp); }

void expect_offset(const json& entry, const char* point, const char* frame_joint, const double* d) {
  assert_string_equal(entry["point"].get<std::string>().c_str(), point);
  assert_string_equal(entry["frame_joint"].get<std::string>().c_str(), frame_joint);
  // The truth was built from the very numbers the fit folder holds: the mean of
  // exact samples, to rounding (18 frames).
  for (int c = 0; c < 3; ++c) assert_true(std::abs(entry["offset"][c].get<double>() - d[c]) < 1e-9);
  assert_int_equal(entry["samples"].get<int>(), 18);
}

// Learned back from JSON and CSV truth; `fit --offsets` moves the mapped
// points by R d and leaves every other output number as it was.
void test_round_trip(void**) {
  for (const char* truth : {"truth.json", "truth.csv"}) {
    const std::string out = path(std::string("off_") + truth + ".json");
    Run r = run("offsets learn --fit " + q(path("fit0")) + " --truth " + q(path(truth)) + " --map " +
                q(path("map.json")) + " --out " + q(out));
    if (r.rc != 0) std::fprintf(stderr, "%s\n", r.out.c_str());
    assert_int_equal(r.rc, 0);
    assert_true(contains(r.out, "learned 3 offsets from 18 frames"));
    json o = load(out);
    assert_string_equal(o["format"].get<std::string>().c_str(), "mvfit-offsets-1");
    assert_string_equal(o["layout"].get<std::string>().c_str(), "BODY_25");
    assert_int_equal(o["offsets"].size(), 3);
    expect_offset(o["offsets"][0], "joint:left_hip", "pelvis", kHip);
    expect_offset(o["offsets"][1], "joint:left_knee", "left_hip", kKnee);
    expect_offset(o["offsets"][2], "keypoint:MidHip", "pelvis", kMidHip);
  }
  const std::string off = path("off_truth.json.json");
  Run r = run("fit " + inputs() + " --no-glb --offsets " + q(off) + " --out " + q(path("fit1")));
  assert_int_equal(r.rc, 0);
  assert_string_equal(load(path("fit1/summary.json"))["offsets"].get<std::string>().c_str(), off.c_str());
  const std::vector<Frame> a = read_frames(path("fit0")), b = read_frames(path("fit1"));
  assert_int_equal(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    assert_true(a[i].pose == b[i].pose);  // the fit itself is unchanged
    double h[3], k[3], m[3];
    planted_world(a[i], h, k, m);
    for (int j = 0; j < 24; ++j)
      for (int c = 0; c < 3; ++c) {
        const double want = a[i].joints[3 * j + c] + (j == 1 ? h[c] : j == 4 ? k[c] : 0.0);
        assert_true(std::abs(b[i].joints[3 * j + c] - want) < 2e-7);  // files round to 1e-7 m
      }
    for (int kp = 0; kp < 25; ++kp)
      for (int c = 0; c < 3; ++c) {
        const double want = a[i].kp[3 * kp + c] + (kp == 8 ? m[c] : 0.0);
        assert_true(std::abs(b[i].kp[3 * kp + c] - want) < 2e-7);
      }
  }
  char name[32];
  std::snprintf(name, sizeof name, "fit1/frames/%06ld.json", a[0].number);
  assert_string_equal(load(path(name))["offsets"].get<std::string>().c_str(), off.c_str());
}

// Every bad input: its exit code, a message naming the problem, no --out file.
void expect_fail(const std::string& args, int rc, const char* needle, const std::string& out) {
  Run r = run(args);
  if (r.rc != rc || !contains(r.out, needle))
    std::fprintf(stderr, "expected exit %d naming '%s', got %d:\n%s\n", rc, needle, r.rc, r.out.c_str());
  assert_int_equal(r.rc, rc);
  assert_true(contains(r.out, needle));
  if (!out.empty()) assert_false(fs::exists(out));
}

void test_bad_inputs(void**) {
  const std::string out = path("bad.json");
  auto learn = [&](const std::string& truth, const std::string& map = "", const std::string& extra = "") {
    return "offsets learn --fit " + q(path("fit0")) + " --truth " + q(truth) + " --map " +
           (map.empty() ? q(path("map.json")) : map) + " --out " + q(out) + " " + extra;
  };
  write("cut.json", R"({"joints": ["hip_l"], "units": "m", "frames": [{"0": [[1, 2)");
  write("shape.json", R"({"joints": ["hip_l", "knee_l"], "units": "m", "frames": [{"0": [[1, 2, 3]]}]})");
  write("nan.csv", "frame,joint,x,y,z\n0,hip_l,1,nan,3\n");
  write("empty.json", R"({"joints": ["hip_l"], "units": "m", "frames": []})");
  write("names.json", R"({"joints": ["hip"], "units": "m", "frames": [{"0": [[1, 2, 3]]}]})");
  write("badpoint.json", R"({"format": "mvfit-joint-map-1", "joints": [{"truth": "hip_l", "point": "keypoint:Hip"}]})");
  write("badjoint.json", R"({"format": "mvfit-joint-map-1", "joints": [{"truth": "hip_l", "point": "joint:lefthip"}]})");
  expect_fail(learn(path("absent.json")), 3, "absent.json", out);
  expect_fail(learn(path("cut.json")), 3, "ends early", out);
  expect_fail(learn(path("shape.json")), 3, "expected a list of 2", out);
  expect_fail(learn(path("nan.csv")), 3, "not finite", out);
  expect_fail(learn(path("empty.json")), 3, "\"frames\" is empty", out);
  expect_fail(learn(path("names.json")), 3, "no joint 'hip_l'", out);
  expect_fail(learn(path("truth.json"), q(path("badpoint.json"))), 3, "no keypoint 'Hip'", out);
  expect_fail(learn(path("truth.json"), q(path("badjoint.json"))), 3, "'lefthip' is not a joint of the SMPL family", out);
  expect_fail(learn(path("truth.json"), "shelves"), 2, "not a built-in map", out);
  expect_fail(learn(path("two.json")), 2, "choose one with --person", out);
  expect_fail(learn(path("two.json"), "", "--person 7"), 3, "no such person", out);
  expect_fail(learn(path("truth.json"), "", "--frames 500:"), 5, "has ground truth", out);
  expect_fail(learn(path("truth.json"), "", "--frames x"), 2, "expected A:B", out);
  expect_fail("offsets learn --fit " + q(path("nofit")) + " --truth " + q(path("truth.json")) + " --map shelf --out " + q(out),
              3, "no such folder", out);
  write("exists.json", "{}");
  expect_fail("offsets learn --fit " + q(path("fit0")) + " --truth " + q(path("truth.json")) + " --map " +
                  q(path("map.json")) + " --out " + q(path("exists.json")),
              4, "--force", "");
  // fit --offsets: a missing file, offsets of another layout, learning on top of offsets.
  expect_fail("fit " + inputs() + " --offsets " + q(path("absent.json")) + " --out " + q(path("f2")), 3, "absent.json",
              path("f2"));
  expect_fail("fit " + inputs("BODY_25B") + " --offsets " + q(path("off_truth.json.json")) + " --out " + q(path("f2")),
              3, "learned for layout BODY_25", path("f2"));
  expect_fail("offsets learn --fit " + q(path("fit1")) + " --truth " + q(path("truth.json")) + " --map " +
                  q(path("map.json")) + " --out " + q(out),
              3, "without offsets", out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: test_cli_offsets PATH_TO_MVFIT\n");
    return 2;
  }
  g_bin = argv[1];
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_round_trip), cmocka_unit_test(test_bad_inputs)};
  return cmocka_run_group_tests(tests, setup, teardown);
}
