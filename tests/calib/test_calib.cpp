// Calibration readers and writers: round trips through every writer, units,
// format detection, and one test per malformed-input case of every reader.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/camera/rotation.hpp"
#include "core/common/error.hpp"
#include "io/calib/calib.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

using namespace mvfit;

namespace {

const char* kToml = R"([cam_01]
name = "cam_01"
size = [ 1088.0, 1920.0]
matrix = [ [ 1681.2, 0.0, 532.9], [ 0.0, 1681.0, 948.1], [ 0.0, 0.0, 1.0]]
distortions = [ -0.0007, 0.002, 9.5e-06, 1.0e-05]
rotation = [ 1.68, 1.04, -0.41]
translation = [ 0.32, 0.95, 2.89]
fisheye = false

[metadata]
adjusted = false
)";

const char* kYaml = R"(%YAML:1.0
---
names:
   - "c1"
K_c1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1000., 0., 500., 0., 1000., 400., 0., 0., 1. ]
dist_c1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
R_c1: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0.1, 0.2, 0.3 ]
T_c1: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0.1, 0.2, 3.0 ]
)";

const char* kQca = R"(<?xml version='1.0' encoding='ASCII'?>
<calibration>
  <cameras>
    <camera serial="c1">
      <fov_video bottom="1919" left="0" right="1087" top="0"/>
      <transform r11="1" r12="0" r13="0" r21="0" r22="1" r23="0" r31="0" r32="0" r33="1" x="100" y="200" z="3000"/>
      <intrinsic centerPointU="34110" centerPointV="60680" focalLengthU="107599" focalLengthV="107588" radialDistortion1="-0.046" radialDistortion2="0.139" radialDistortion3="0" skew="0" tangentalDistortion1="0.0006" tangentalDistortion2="0.0007"/>
    </camera>
  </cameras>
</calibration>
)";

const char* kJson = R"({"format": "mvfit-calibration", "version": 1, "units": "m",
 "cameras": [{"name": "c1", "size": [1920, 1080], "K": [[1000, 0, 960], [0, 1000, 540], [0, 0, 1]],
  "distortion": {"model": "opencv", "coefficients": [-0.1, 0.01, 0, 0]},
  "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation": [0, 0, 3]}]}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  if (p == std::string::npos) {
    std::fprintf(stderr, "test bug: '%s' not in the base text\n", from.c_str());
    std::abort();
  }
  return s.replace(p, from.size(), to);
}
std::string cut_at(const std::string& s, const std::string& marker) { return s.substr(0, s.find(marker) + marker.size()); }

struct Case {
  const char* name;
  std::string text;
  Errc code;
  const char* needle;  // must appear in the message
};

void expect_parse_error(void** state) {
  const Case& c = *static_cast<Case*>(*state);
  try {
    calib::parse(c.text, "input", {});
    fail_msg("%s: parsed without error", c.name);
  } catch (const Error& e) {
    std::printf("%-22s -> %d: %s\n", c.name, static_cast<int>(e.code()), e.what());
    if (e.code() != c.code) fail_msg("%s: code %d, expected %d", c.name, static_cast<int>(e.code()), static_cast<int>(c.code));
    if (std::string(e.what()).find(c.needle) == std::string::npos) fail_msg("%s: message lacks '%s'", c.name, c.needle);
  }
}

std::vector<Case>& cases() {
  static std::vector<Case> v = {
      // TOML
      {"toml_malformed", replace(kToml, "0.0, 532.9]", "0.0 532.9]"), Errc::format, "TOML syntax error"},
      {"toml_truncated", cut_at(kToml, "[ 1681.2, 0.0,"), Errc::truncated, "ends early"},
      {"toml_wrong_type", replace(kToml, "rotation = [ 1.68, 1.04, -0.41]", "rotation = \"x\""), Errc::shape, "rotation: expected an array of numbers, found a string"},
      {"toml_wrong_size", replace(kToml, "[ 0.32, 0.95, 2.89]", "[ 0.32, 0.95]"), Errc::shape, "translation: expected 3 numbers, found 2"},
      {"toml_wrong_size_dist", replace(kToml, "[ -0.0007, 0.002, 9.5e-06, 1.0e-05]", "[ -0.0007, 0.002, 9.5e-06]"), Errc::shape, "expected 4, 5 or 8"},
      {"toml_empty", "", Errc::format, "empty"},
      {"toml_missing", replace(kToml, "rotation = [ 1.68, 1.04, -0.41]\n", ""), Errc::missing, "missing key 'rotation'"},
      {"toml_no_cameras", "[metadata]\nadjusted = false\n", Errc::missing, "no camera tables"},
      {"toml_nonfinite", replace(kToml, "[ 0.32, 0.95, 2.89]", "[ nan, 0.95, 2.89]"), Errc::nonfinite, "translation[0]"},
      {"toml_units", replace(kToml, "[ 0.32, 0.95, 2.89]", "[ 320.0, 950.0, 2890.0]"), Errc::units, "units_to_metres"},
      // YAML
      {"yaml_malformed", replace(kYaml, "   rows: 3\n   cols: 3", "   rows: 3\n  - cols: 3"), Errc::format, "YAML syntax error"},
      {"yaml_truncated", cut_at(kYaml, "data: [ 0.1, 0.2,"), Errc::truncated, "ends early"},
      {"yaml_wrong_type", replace(kYaml, "[ 0.1, 0.2, 0.3 ]", "[ 0.1, abc, 0.3 ]"), Errc::shape, "'abc' is not a number"},
      {"yaml_wrong_size", replace(kYaml, "0., 0., 1. ]", "0., 1. ]"), Errc::shape, "data has 8 values"},
      {"yaml_empty", "%YAML:1.0\n", Errc::format, "empty"},
      {"yaml_missing", cut_at(kYaml, "   data: [ 0.1, 0.2, 0.3 ]\n"), Errc::missing, "missing key 'T_c1'"},
      {"yaml_nonfinite", replace(kYaml, "[ 0.1, 0.2, 3.0 ]", "[ 0.1, .nan, 3.0 ]"), Errc::nonfinite, "T_c1.data[1]"},
      {"yaml_huge_rows", replace(kYaml, "   rows: 3\n   cols: 3", "   rows: 1e20\n   cols: 3"), Errc::inval, "K_c1.rows: expected a whole number"},
      // Qualisys
      {"qca_malformed", replace(kQca, "r12=\"0\"", "r12=0"), Errc::format, "XML error"},
      {"qca_truncated", cut_at(kQca, "<intrinsic centerPointU=\"34110\""), Errc::truncated, "ends before"},
      {"qca_wrong_type", replace(kQca, "focalLengthU=\"107599\"", "focalLengthU=\"abc\""), Errc::shape, "focalLengthU=\"abc\" is not a number"},
      {"qca_wrong_size", replace(kQca, "right=\"1087\"", "right=\"-5\""), Errc::inval, "<fov_video> is empty"},
      {"qca_empty", "   \n", Errc::format, "empty"},
      {"qca_missing", replace(kQca, "r33=\"1\" ", ""), Errc::missing, "no attribute 'r33'"},
      {"qca_not_rotation", replace(kQca, "r11=\"1\"", "r11=\"2\""), Errc::inval, "not a rotation"},
      {"qca_nonfinite", replace(kQca, "x=\"100\"", "x=\"inf\""), Errc::nonfinite, "x is not finite"},
      {"qca_huge_size", replace(kQca, "right=\"1087\"", "right=\"1e20\""), Errc::inval, "width: expected a whole number"},
      // JSON
      {"json_malformed", replace(kJson, "[0, 1000, 540]", "[0, 1000 540]"), Errc::format, "JSON syntax error"},
      {"json_truncated", cut_at(kJson, "\"K\": [[1000, 0,"), Errc::truncated, "ends early"},
      {"json_wrong_type", replace(kJson, "\"translation\": [0, 0, 3]", "\"translation\": \"x\""), Errc::shape, "translation: expected an array of numbers, found string"},
      {"json_wrong_size", replace(kJson, "[0, 0, 3]", "[0, 3]"), Errc::shape, "translation: expected 3 numbers, found 2"},
      {"json_empty", "\n", Errc::format, "empty"},
      {"json_missing", replace(kJson, "\"K\": [[1000, 0, 960], [0, 1000, 540], [0, 0, 1]],", ""), Errc::missing, "missing key 'K'"},
      {"json_bad_units", replace(kJson, "\"units\": \"m\"", "\"units\": \"feet\""), Errc::units, "unknown units 'feet'"},
      {"json_no_cameras", "{\"cameras\": []}", Errc::missing, "\"cameras\" is empty"},
      // Detection
      {"unknown_format", "just some text\nwithout structure\n", Errc::format, "not a calibration file"},
  };
  return v;
}

void test_valid_bases_parse(void**) {
  for (const char* t : {kToml, kYaml, kQca, kJson}) {
    const Rig r = calib::parse(t, "input", {});
    assert_int_equal(r.size(), 1);
  }
  assert_int_equal(static_cast<int>(calib::detect(kToml, "x")), static_cast<int>(calib::Format::toml));
  assert_int_equal(static_cast<int>(calib::detect(kYaml, "x")), static_cast<int>(calib::Format::yaml));
  assert_int_equal(static_cast<int>(calib::detect(kQca, "x")), static_cast<int>(calib::Format::qualisys));
  assert_int_equal(static_cast<int>(calib::detect(kJson, "x")), static_cast<int>(calib::Format::json));
  // Qualisys: millimetres -> metres, camera -> world pose inverted.
  const Rig q = calib::parse(kQca, "input", {});
  assert_true((q[0].centre() - Eigen::Vector3d(0.1, 0.2, 3.0)).norm() < 1e-12);
  assert_true(std::abs(q[0].fx - 107599 / 64.0) < 1e-12);
  assert_int_equal(q[0].width, 1088);
}

void test_units(void**) {
  const std::string mm = replace(kToml, "[ 0.32, 0.95, 2.89]", "[ 320.0, 950.0, 2890.0]");
  calib::LoadOptions o;
  o.units_to_metres = 0.001;
  const Rig r = calib::parse(mm, "input", o);
  assert_true((r[0].t - Eigen::Vector3d(0.32, 0.95, 2.89)).norm() < 1e-12);
  const Rig j = calib::parse(replace(replace(kJson, "\"units\": \"m\"", "\"units\": \"mm\""), "[0, 0, 3]", "[0, 0, 3000]"), "in", {});
  assert_true(std::abs(j[0].t.z() - 3.0) < 1e-12);
}

Rig sample_rig() {
  Rig rig;
  Camera a;
  a.name = "left-1";
  a.width = 1920;
  a.height = 1080;
  a.fx = 1234.5678901234567;
  a.fy = 1230.1;
  a.cx = 960.3;
  a.cy = 539.7;
  a.skew = 0.25;
  a.model = Distortion::opencv;
  a.dist = {-0.21, 0.05, 0.0007, -0.0004, 0.01, 0.3, 0.02, 0.001};
  a.R = rodrigues_to_matrix(Eigen::Vector3d(0.3, -2.0, 0.7));
  a.t = Eigen::Vector3d(0.1234567890123, -1.5, 4.25);
  rig.add(a);
  Camera b = a;
  b.name = "fish";
  b.model = Distortion::fisheye;
  b.dist = {0.03, -0.01, 0.002, -0.0003, 0, 0, 0, 0};
  b.R = rodrigues_to_matrix(Eigen::Vector3d(-1.0, 0.2, 3.0));
  rig.add(b);
  Camera c = a;
  c.name = "plain";
  c.model = Distortion::none;
  c.dist.fill(0);
  c.skew = 0;
  c.width = c.height = 0;
  rig.add(c);
  return rig;
}

void same_rig(const Rig& a, const Rig& b, double rot_tol) {
  assert_int_equal(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    assert_string_equal(a[i].name.c_str(), b[i].name.c_str());
    assert_int_equal(a[i].width, b[i].width);
    assert_int_equal(a[i].height, b[i].height);
    assert_int_equal(static_cast<int>(a[i].model), static_cast<int>(b[i].model));
    assert_true(a[i].fx == b[i].fx && a[i].fy == b[i].fy && a[i].cx == b[i].cx && a[i].cy == b[i].cy && a[i].skew == b[i].skew);
    for (int k = 0; k < 8; ++k) assert_true(a[i].dist[static_cast<size_t>(k)] == b[i].dist[static_cast<size_t>(k)]);
    assert_true((a[i].R - b[i].R).cwiseAbs().maxCoeff() <= rot_tol);
    assert_true((a[i].t - b[i].t).norm() == 0);
  }
}

void test_round_trips(void**) {
  const Rig rig = sample_rig();
  // TOML stores Rodrigues vectors: R round trips to rounding, the rest exactly.
  same_rig(rig, calib::parse(calib::write_toml(rig), "toml", {}), 1e-14);
  same_rig(rig, calib::parse(calib::write_json(rig), "json", {}), 0);
  same_rig(rig, calib::parse(calib::write_yaml(rig), "yaml", {}), 0);  // Rot_ is read first
  const std::string dir = MVFIT_BINARY_DIR;
  calib::save_yaml_pair(rig, dir + "/h4_intri.yml", dir + "/extri.yml");
  same_rig(rig, calib::load_yaml_pair(dir + "/h4_intri.yml", dir + "/extri.yml"), 0);
  same_rig(rig, calib::load(dir + "/h4_intri.yml"), 0);  // pairs with the extri.yml beside it
  for (const char* ext : {".toml", ".json", ".yml"}) {
    const std::string p = dir + "/h4_rig" + ext;
    calib::save(rig, p);
    same_rig(rig, calib::load(p), 1e-14);
  }
}

// Written exactly as OpenCV's FileStorage (and so EasyMocap) writes: numeric
// names, scientific notation, data wrapped over lines, R_ and Rot_ both present.
const char* kCvIntri = R"(%YAML:1.0
---
names:
   - "1"
   - "2"
K_1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.1523456789012345e+03, 0., 9.6012500000000000e+02, 0.,
       1.1530000000000000e+03, 5.4037500000000000e+02, 0., 0., 1. ]
dist_1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.1000000000000001e-01, 5.0000000000000003e-02,
       6.9999999999999999e-04, -4.0000000000000002e-04, 0. ]
K_2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.2000000000000000e+03, 0., 9.6000000000000000e+02, 0.,
       1.2000000000000000e+03, 5.4000000000000000e+02, 0., 0., 1. ]
D_2: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 1.0000000000000001e-01, 0., 0., 0., 0. ]
)";
const char* kCvExtri = R"(%YAML:1.0
---
names:
   - "1"
   - "2"
R_1: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.0000000000000001e-01, -2.0000000000000001e-01,
       2.9999999999999999e-01 ]
Rot_1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.3575480327791882e-01, -3.0293271340263717e-01,
       -1.8054007669439773e-01, 2.8316496056507368e-01,
       9.5058061790609139e-01, -1.2733457491763034e-01,
       2.1019170595074291e-01, 6.8031316404939965e-02,
       9.7529030895304569e-01 ]
T_1: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.0000000000000001e-01, -5.0000000000000003e-02, 3. ]
R_2: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0., 1.5707963267948966e+00, 0. ]
T_2: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -2., 0., 2.5000000000000000e+00 ]
)";

void test_opencv_style_yaml(void**) {
  const std::string dir = MVFIT_BINARY_DIR;
  {
    std::ofstream(dir + "/h4_cv_intri.yml") << kCvIntri;
    std::ofstream(dir + "/h4_cv_extri.yml") << kCvExtri;
  }
  const Rig r = calib::load_yaml_pair(dir + "/h4_cv_intri.yml", dir + "/h4_cv_extri.yml");
  assert_int_equal(r.size(), 2);
  assert_string_equal(r[0].name.c_str(), "1");
  assert_true(r[0].fx == 1.1523456789012345e+03 && r[0].cy == 5.4037500000000000e+02);
  assert_true(std::abs(r[0].dist[0] + 0.21) < 1e-15 && std::abs(r[0].dist[3] + 0.0004) < 1e-15 && r[0].dist[4] == 0);
  assert_true(std::abs(r[1].dist[0] - 0.1) < 1e-15);  // D_ instead of dist_
  // Rot_ (used) and R_ (Rodrigues) describe the same rotation.
  assert_true((r[0].R - rodrigues_to_matrix(Eigen::Vector3d(0.1, -0.2, 0.3))).cwiseAbs().maxCoeff() < 1e-12);
  assert_true((r[1].R - rodrigues_to_matrix(Eigen::Vector3d(0, M_PI / 2, 0))).cwiseAbs().maxCoeff() < 1e-15);
  assert_true((r[1].t - Eigen::Vector3d(-2, 0, 2.5)).norm() == 0);
  assert_int_equal(r[0].width, 0);  // no H_/W_: unknown
  // Extrinsics missing a camera: the message names the extri file and the key.
  std::string ex = kCvExtri;
  ex = ex.substr(0, ex.find("T_2:"));
  std::ofstream(dir + "/h4_cv_extri_bad.yml") << ex;
  try {
    calib::load_yaml_pair(dir + "/h4_cv_intri.yml", dir + "/h4_cv_extri_bad.yml");
    fail_msg("loaded extrinsics without T_2");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::missing));
    assert_non_null(std::strstr(e.what(), "h4_cv_extri_bad.yml"));
    assert_non_null(std::strstr(e.what(), "T_2"));
  }
}

// Every prefix of every format (a file cut anywhere) either parses or fails
// with an mvfit::Error - never another exception, never a crash.
void test_every_truncation(void**) {
  const Rig rig = sample_rig();
  std::vector<std::string> texts = {calib::write_toml(rig), calib::write_json(rig), calib::write_yaml(rig), kQca,
                                    kToml, kYaml, kJson};
  // The demo's real files too: required in CI, a visible skip elsewhere.
  for (const char* f : {"pose2sim-demo/calibration/Calib_qualisys.toml", "pose2sim-demo/calibration/Calib.qca.txt"}) {
    if (!MVFIT_SHARED_DATA_OPTIONAL(f)) continue;
    std::ifstream in(std::string(MVFIT_SHARED_DATA) + "/" + f);
    assert_true(in.good());
    texts.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  long parsed = 0, failed = 0;
  for (const std::string& t : texts)
    for (size_t n = 0; n < t.size(); n += 3) {
      try {
        calib::parse(t.substr(0, n), "prefix", {});
        ++parsed;
      } catch (const Error&) {
        ++failed;
      } catch (const std::exception& e) {
        fail_msg("prefix of %zu bytes: non-mvfit exception: %s", n, e.what());
      }
    }
  std::printf("truncations: %ld parsed (cut between cameras), %ld failed cleanly\n", parsed, failed);
  assert_true(failed > 0);
}

void test_io_errors(void**) {
  try {
    calib::load("/nonexistent/dir/calib.toml");
    fail_msg("loaded a missing file");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::io));
    assert_non_null(std::strstr(e.what(), "/nonexistent/dir/calib.toml"));
  }
  try {
    calib::save(sample_rig(), "/nonexistent/dir/out.toml");
    fail_msg("wrote to a missing folder");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::io));
  }
  try {
    calib::save(sample_rig(), "/tmp/out.txt");
    fail_msg("guessed a format from .txt");
  } catch (const Error& e) {
    assert_int_equal(static_cast<int>(e.code()), static_cast<int>(Errc::inval));
  }
}

}  // namespace

int main() {
  std::vector<CMUnitTest> tests = {
      cmocka_unit_test(test_valid_bases_parse),
      cmocka_unit_test(test_units),
      cmocka_unit_test(test_round_trips),
      cmocka_unit_test(test_io_errors),
      cmocka_unit_test(test_opencv_style_yaml),
      cmocka_unit_test(test_every_truncation),
  };
  std::vector<Case*> ptrs;
  for (Case& c : cases()) ptrs.push_back(&c);
  for (Case*& p : ptrs) {
    CMUnitTest t{};
    t.name = p->name;
    t.test_func = expect_parse_error;
    t.initial_state = p;
    tests.push_back(t);
  }
  return mvfit_test_exit(_cmocka_run_group_tests("calib", tests.data(), tests.size(), nullptr, nullptr));
}
