// Mutation fuzzing of the calibration readers through the C API (fuzz.hpp):
// mvfit_rig_load (format detected by content), mvfit_rig_load_opts with the
// format forced, and mvfit_rig_load_pair, on every format src/io/calib reads:
// Pose2Sim TOML, OpenCV YAML (one file, and an intri/extri pair), mvfit JSON
// and Qualisys XML. Seeds: a two-camera rig (OpenCV and fisheye lenses) saved by
// mvfit_rig_save in each writable format, and a two-camera .qca.txt.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fuzz.hpp"
#include "mvfit/mvfit.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

const char* kQca = R"(<?xml version='1.0' encoding='ASCII'?>
<calibration source="fuzz">
  <cameras>
    <camera serial="c1" model="Miqus">
      <fov_video bottom="1919" left="0" right="1087" top="0"/>
      <transform r11="1" r12="0" r13="0" r21="0" r22="1" r23="0" r31="0" r32="0" r33="1" x="100" y="200" z="3000"/>
      <intrinsic centerPointU="34110" centerPointV="60680" focalLengthU="107599" focalLengthV="107588" radialDistortion1="-0.046" radialDistortion2="0.139" radialDistortion3="0" skew="0" tangentalDistortion1="0.0006" tangentalDistortion2="0.0007"/>
    </camera>
    <camera serial="c2">
      <fov_video bottom="1079" left="8" right="1927" top="4"/>
      <transform r11="0" r12="-1" r13="0" r21="1" r22="0" r23="0" r31="0" r32="0" r33="1" x="-1500" y="20" z="2500"/>
      <intrinsic centerPointU="61000" centerPointV="34000" focalLengthU="90000" focalLengthV="90010" radialDistortion1="0.01" radialDistortion2="0" tangentalDistortion1="0" tangentalDistortion2="0"/>
    </camera>
  </cameras>
</calibration>
)";

mvfit_camera_desc camera(const char* name, int model) {
  mvfit_camera_desc c;
  mvfit_camera_desc_init(&c);
  std::strcpy(c.name, name);
  c.width = 1920;
  c.height = 1080;
  c.fx = 1000.5;
  c.fy = 1001.25;
  c.cx = 960.125;
  c.cy = 540.5;
  c.distortion_model = model;
  const double d[4] = {-0.1, 0.01, 0.001, -0.002};
  for (int k = 0; k < 4; ++k) c.distortion[k] = d[k];
  const double r[3] = {0.1, model == MVFIT_DISTORTION_FISHEYE ? 1.2 : -0.3, 0.2};
  mvfit_rotation_to_matrix(c.rotation, r);
  c.translation[0] = 0.25;
  c.translation[1] = -0.5;
  c.translation[2] = 3.0;
  return c;
}

// The seed files, written by the library itself (dir/rig.toml, .yml, .json, intri.yml + extri.yml).
void write_seeds(const std::string& dir) {
  const mvfit_camera_desc cams[2] = {camera("cam_01", MVFIT_DISTORTION_OPENCV),
                                     camera("cam_02", MVFIT_DISTORTION_FISHEYE)};
  mvfit_rig* rig = nullptr;
  assert_int_equal(mvfit_rig_new(&rig, cams, 2), 0);
  for (const char* ext : {".toml", ".yml", ".json"})
    assert_int_equal(mvfit_rig_save(rig, (dir + "/rig" + ext).c_str(), MVFIT_CALIB_AUTO), 0);
  assert_int_equal(mvfit_rig_save_pair(rig, (dir + "/intri.yml").c_str(), (dir + "/extri.yml").c_str()), 0);
  mvfit_rig_free(rig);
  fuzz::spit(dir + "/rig.qca.txt", kQca);
}

// A loaded rig must describe its cameras and project a point.
int use_rig(int rc, mvfit_rig* const& rig) {  // by reference: read after the load
  if (rc != 0) {
    assert_null(rig);
    return rc;
  }
  size_t n = 0;
  assert_int_equal(mvfit_rig_camera_count(&n, rig), 0);
  assert_true(n > 0);
  for (size_t i = 0; i < n; ++i) {
    mvfit_camera_desc c;
    // A name longer than mvfit_camera_desc holds loads, but cannot be copied out.
    const int got = mvfit_rig_camera(&c, rig, i);
    if (got == MVFIT_EBUFSIZE) assert_true(mvfit_error_last()->message[0] != 0);
    else assert_int_equal(got, 0);
    if (got == 0) {
      assert_true(std::isfinite(c.fx) && c.fx > 0 && std::memchr(c.name, 0, sizeof c.name));
      size_t found = n;  // the name handed out finds its camera
      assert_int_equal(mvfit_rig_find_camera(&found, rig, c.name), 0);
      assert_int_equal(found, i);
    }
    const double p[3] = {0.1, 0.2, 0.3};
    double uv[2];
    assert_int_equal(mvfit_rig_project(uv, nullptr, rig, i, p, 1), 0);
  }
  mvfit_rig_free(rig);
  return 0;
}

// Mutants of one seed through mvfit_rig_load and mvfit_rig_load_opts with the
// format forced (so a mutant that detection would send elsewhere still reaches
// that format's parser), then every truncation.
void fuzz_format(const std::string& file, int format, int rounds, unsigned seed, bool qca = false) {
  const std::string dir = fuzz::scratch();
  const std::string base = fuzz::slurp(dir + "/" + file);
  fuzz::Tally tally("calibration " + file);
  const std::string path = dir + "/mutant" + (qca ? ".qca.txt" : "");
  mvfit_rig_load_options forced = MVFIT_RIG_LOAD_OPTIONS_INIT;
  forced.format = format;
  const std::function<int(const std::string&)> load = [&](const std::string& p) {
    mvfit_rig* rig = nullptr;
    return use_rig(mvfit_rig_load(&rig, p.c_str()), rig);
  };
  const std::function<int(const std::string&)> load_forced = [&](const std::string& p) {
    mvfit_rig* rig = nullptr;
    return use_rig(mvfit_rig_load_opts(&rig, p.c_str(), &forced), rig);
  };
  run_case(tally, path, base, load);
  assert_int_equal(tally.count(0), 1);
  fuzz::Mutator mutate(seed, true);
  for (int r = 0; r < rounds; ++r) run_case(tally, path, mutate(base), r % 2 ? load : load_forced);
  for (const auto& t : fuzz::truncations(base, 3)) run_case(tally, path, t, load_forced);
  tally.print();
  assert_true(tally.count(0) > 10 && tally.count(MVFIT_EFORMAT) > 10);
}

void test_toml(void**) { fuzz_format("rig.toml", MVFIT_CALIB_TOML, 1500, 501); }
void test_yaml(void**) { fuzz_format("rig.yml", MVFIT_CALIB_YAML, 1000, 502); }
void test_qualisys(void**) { fuzz_format("rig.qca.txt", MVFIT_CALIB_QUALISYS, 1500, 504, true); }

void test_json(void**) {
  fuzz_format("rig.json", MVFIT_CALIB_JSON, 1500, 503);
  // Regression (found here): a number beyond double's range (1e400) escaped the
  // JSON reader as nlohmann's out_of_range, MVFIT_EINTERNAL at the C API.
  std::string text = fuzz::slurp(fuzz::scratch() + "/rig.json");
  text.replace(text.find("0.25"), 4, "1e400");
  const std::string path = fuzz::scratch() + "/overflow.json";
  fuzz::spit(path, text);
  mvfit_rig* rig = nullptr;
  assert_int_equal(mvfit_rig_load(&rig, path.c_str()), MVFIT_ENONFINITE);
  assert_null(rig);
  // Regression (found by test_toml): a camera name holding a NUL ("\u0000")
  // loaded, and the name mvfit_rig_camera handed out did not find its camera.
  text = fuzz::slurp(fuzz::scratch() + "/rig.json");
  text.replace(text.find("cam_01"), 6, "cam\\u0000_01");
  fuzz::spit(path, text);
  assert_int_equal(mvfit_rig_load(&rig, path.c_str()), MVFIT_EINVAL);
  assert_null(rig);
}

// The EasyMocap pair: one of the two files mutated at a time, through
// mvfit_rig_load_pair and through mvfit_rig_load(intri.yml) finding extri.yml beside it.
void test_yaml_pair(void**) {
  const std::string dir = fuzz::scratch();
  const std::string intri = fuzz::slurp(dir + "/intri.yml"), extri = fuzz::slurp(dir + "/extri.yml");
  const std::string pair = dir + "/pair";
  fuzz::Tally tally("calibration intri.yml + extri.yml");
  fuzz::Mutator mutate(505, true);
  std::filesystem::create_directories(pair);
  for (int r = 0; r < 1000; ++r) {
    const bool on_intri = r % 2 == 0;
    const std::string other = pair + (on_intri ? "/extri.yml" : "/intri.yml");
    fuzz::spit(other, on_intri ? extri : intri);
    const std::string bytes = r < 2 ? (on_intri ? intri : extri) : mutate(on_intri ? intri : extri);
    run_case(tally, pair + (on_intri ? "/intri.yml" : "/extri.yml"), bytes, [&](const std::string&) {
      mvfit_rig* rig = nullptr;
      if (r % 4 < 2)
        return use_rig(mvfit_rig_load_pair(&rig, (pair + "/intri.yml").c_str(),
                                           (pair + "/extri.yml").c_str(), nullptr), rig);
      return use_rig(mvfit_rig_load(&rig, (pair + "/intri.yml").c_str()), rig);
    });
    if (r < 2) assert_int_equal(tally.count(0), r + 1);  // the seeds load
  }
  tally.print();
  assert_true(tally.count(0) > 10 && tally.count(MVFIT_EFORMAT) > 10);
}

int setup(void**) {
  write_seeds(fuzz::scratch());
  return 0;
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {cmocka_unit_test(test_toml), cmocka_unit_test(test_yaml),
                              cmocka_unit_test(test_json), cmocka_unit_test(test_qualisys),
                              cmocka_unit_test(test_yaml_pair)};
  return cmocka_run_group_tests(tests, setup, nullptr);
}
