// OpenPose and EasyMocap keypoint readers and folder discovery, on generated
// files (one test per malformed case, each with its exact code) and on the
// Pose2Sim demo.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "io/keypoints/keypoint_folders.hpp"
#include "io/keypoints/keypoint_json.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

using namespace mvfit;
using io::KeypointFormat;
namespace fs = std::filesystem;

namespace {

fs::path g_dir;

std::string write(const std::string& rel, const std::string& text) {
  const fs::path p = g_dir / rel;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

void expect(const std::function<void()>& fn, Errc code, const char* needle) {
  try {
    fn();
  } catch (const Error& e) {
    if (e.code() != code || !std::strstr(e.what(), needle))
      fail_msg("expected code %d with '%s', got %d: %s", static_cast<int>(code), needle,
               static_cast<int>(e.code()), e.what());
    return;
  }
  fail_msg("expected an error containing '%s', got none", needle);
}

void op_error(const std::string& text, int k, Errc code, const char* needle) {
  expect([&] { io::parse_openpose(text, "f.json", k); }, code, needle);
}
void em_error(const std::string& text, int k, Errc code, const char* needle) {
  expect([&] { io::parse_easymocap(text, "f.json", k); }, code, needle);
}

const char* kTwo =
    R"({"version":1.3,"people":[)"
    R"({"person_id":[-1],"pose_keypoints_2d":[1,2,0.5, 3,4,0.0, 5,6,1]},)"
    R"({"person_id":[7],"pose_keypoints_2d":[10,20,0.9, 30,40,0.8, 50,60,0.7]}]})";

int setup(void**) {
  g_dir = fs::temp_directory_path() / ("mvfit_kp_test_" + std::to_string(::getpid()));
  fs::remove_all(g_dir);
  fs::create_directories(g_dir);
  return 0;
}
int teardown(void**) {
  fs::remove_all(g_dir);
  return 0;
}

}  // namespace

// ---------------------------------------------------------------- OpenPose
static void test_op_valid(void**) {
  const auto p = io::parse_openpose(kTwo, "f.json", 3);
  assert_int_equal(p.size(), 2);
  assert_int_equal(p[0].keypoints.size(), 9);
  assert_true(p[0].keypoints[0] == 1 && p[0].keypoints[2] == 0.5 && p[1].keypoints[8] == 0.7);
  assert_int_equal(p[0].id, -1);
  assert_int_equal(p[1].id, 7);
  // expected_k = 0 accepts any K.
  assert_int_equal(io::parse_openpose(kTwo, "f.json", 0).size(), 2);
  // Auto-detection picks OpenPose.
  assert_int_equal(io::parse_keypoint_json(kTwo, "f.json", 3, KeypointFormat::automatic).size(), 2);
}
static void test_op_no_people(void**) {
  assert_int_equal(io::parse_openpose(R"({"version":1.3,"people":[]})", "f", 25).size(), 0);
}
static void test_op_empty_input(void**) {
  op_error("", 3, Errc::format, "f.json: empty input");
  op_error("  \n\t ", 3, Errc::format, "empty input");
}
static void test_op_truncated(void**) {
  const std::string t = kTwo;
  op_error(t.substr(0, t.size() / 2), 3, Errc::truncated, "f.json: JSON ends early");
  op_error(t.substr(0, t.size() - 1), 3, Errc::truncated, "ends early");
}
static void test_op_malformed(void**) {
  op_error(R"({"people": [ {"pose_keypoints_2d": [1, 2, x]} ]})", 3, Errc::format,
           "f.json: JSON syntax error at byte");
  op_error(R"({"people": []} trailing)", 3, Errc::format, "syntax error");
}
static void test_op_top_level_wrong_type(void**) {
  op_error("[1, 2, 3]", 3, Errc::format, "top level is a array");
  expect([] { io::parse_keypoint_json("42", "f", 3, KeypointFormat::automatic); }, Errc::format,
         "top level is a number");
}
static void test_op_missing_people(void**) {
  op_error(R"({"version":1.3})", 3, Errc::missing, "f.json: no \"people\" key");
  expect([] { io::parse_keypoint_json(R"({"version":1.3})", "f", 3, KeypointFormat::automatic); },
         Errc::missing, "neither \"people\"");
}
static void test_op_people_wrong_type(void**) {
  op_error(R"({"people": {"a": 1}})", 3, Errc::format, "\"people\" is a object, expected an array");
}
static void test_op_person_wrong_type(void**) {
  op_error(R"({"people": [[1,2,3]]})", 3, Errc::format, "people[0] is a array, expected an object");
}
static void test_op_missing_keypoints(void**) {
  op_error(R"({"people": [{"person_id":[-1]}]})", 3, Errc::missing,
           "people[0] has no \"pose_keypoints_2d\"");
}
static void test_op_keypoints_wrong_type(void**) {
  op_error(R"({"people": [{"pose_keypoints_2d": "1,2,3"}]})", 1, Errc::shape,
           "people[0].pose_keypoints_2d is a string, expected an array");
}
static void test_op_not_multiple_of_3(void**) {
  op_error(R"({"people": [{"pose_keypoints_2d": [1,2,0.5,3]}]})", 0, Errc::shape,
           "pose_keypoints_2d has 4 values, not a multiple of 3");
}
static void test_op_element_wrong_type(void**) {
  op_error(R"({"people": [{"pose_keypoints_2d": [1,"2",0.5]}]})", 1, Errc::shape,
           "pose_keypoints_2d[1] is a string, expected a number");
  op_error(R"({"people": [{"pose_keypoints_2d": [1,null,0.5]}]})", 1, Errc::shape, "is a null");
}
static void test_op_layout_mismatch(void**) {
  op_error(kTwo, 25, Errc::shape, "people[0].pose_keypoints_2d has 3 keypoints, the layout has 25");
}
static void test_op_people_disagree(void**) {
  op_error(R"({"people": [{"pose_keypoints_2d": [1,2,1]}, {"pose_keypoints_2d": [1,2,1,3,4,1]}]})", 0,
           Errc::shape, "people[1].pose_keypoints_2d has 2 keypoints, an earlier person 1");
}
static void test_op_empty_keypoints(void**) {
  op_error(R"({"people": [{"pose_keypoints_2d": []}]})", 0, Errc::shape, "is empty (no keypoints)");
}
static void test_op_overflow(void**) {
  op_error(R"({"people": [{"pose_keypoints_2d": [1e999,2,1]}]})", 1, Errc::nonfinite, "not finite");
}
static void test_op_negative_confidence(void**) {
  op_error(R"({"people": [{"pose_keypoints_2d": [1,2,-0.5]}]})", 1, Errc::format,
           "keypoint 0: confidence -0.5");
}
static void test_file_errors(void**) {
  expect([] { io::read_keypoint_file((g_dir / "nope.json").string(), 0, KeypointFormat::automatic); },
         Errc::io, "cannot open");
  expect([] { io::read_keypoint_file(g_dir.string(), 0, KeypointFormat::automatic); }, Errc::io,
         "it is a directory");
  const std::string path = write("one.json", kTwo);
  assert_int_equal(io::read_keypoint_file(path, 3, KeypointFormat::openpose).size(), 2);
  // Messages name the file.
  const std::string bad = write("bad.json", R"({"people": 3})");
  expect([&] { io::read_keypoint_file(bad, 3, KeypointFormat::automatic); }, Errc::format,
         bad.c_str());
}

// ---------------------------------------------------------------- EasyMocap
static const char* kAnnots =
    R"({"filename": "images/01/000000.jpg", "height": 1080, "width": 1920, "annots": [)"
    R"({"personID": 3, "bbox": [0, 0, 10, 10, 0.9], "keypoints": [[1,2,0.5],[3,4,0.6]], "isKeyframe": false},)"
    R"({"personID": 5, "bbox": [5, 5, 20, 20, 0.8], "keypoints": [[5,6,0.7],[7,8,0.0]]}]})";

static void test_em_valid(void**) {
  const auto p = io::parse_easymocap(kAnnots, "f.json", 2);
  assert_int_equal(p.size(), 2);
  assert_int_equal(p[0].id, 3);
  assert_int_equal(p[1].id, 5);
  assert_true(p[0].keypoints[3] == 3 && p[1].keypoints[5] == 0.0);
  assert_int_equal(io::parse_keypoint_json(kAnnots, "f", 2, KeypointFormat::automatic).size(), 2);
  // Older EasyMocap files: the top level is the annots list; "id" for personID.
  const auto q = io::parse_keypoint_json(R"([{"id": 9, "keypoints": [[1,2,1],[3,4,1]]}])", "f", 2,
                                         KeypointFormat::automatic);
  assert_int_equal(q.size(), 1);
  assert_int_equal(q[0].id, 9);
  assert_int_equal(io::parse_easymocap(R"({"annots": []})", "f", 2).size(), 0);
  // "keypoints2d" is EasyMocap's alternative key.
  const auto r = io::parse_easymocap(R"({"annots": [{"personID": 1, "keypoints2d": [[1,2,1],[3,4,0.5]]}]})",
                                     "f", 2);
  assert_int_equal(r.size(), 1);
  assert_true(r[0].keypoints[5] == 0.5 && r[0].id == 1);
}
static void test_em_empty(void**) { em_error("", 2, Errc::format, "empty input"); }
static void test_em_truncated(void**) {
  const std::string t = kAnnots;
  em_error(t.substr(0, 120), 2, Errc::truncated, "ends early");
}
static void test_em_malformed(void**) {
  em_error(R"({"annots": [{"keypoints": [[1,2,1],,]}]})", 2, Errc::format, "syntax error");
}
static void test_em_missing_annots(void**) {
  em_error(R"({"filename": "x.jpg"})", 2, Errc::missing, "no \"annots\" key");
}
static void test_em_annots_wrong_type(void**) {
  em_error(R"({"annots": 5})", 2, Errc::format, "\"annots\" is a number, expected an array");
  em_error(R"("annots")", 2, Errc::format, "top level is a string");
}
static void test_em_missing_keypoints(void**) {
  em_error(R"({"annots": [{"personID": 0, "bbox": [0,0,1,1,1]}]})", 2, Errc::missing,
           "annots[0] has no \"keypoints\"");
}
static void test_em_keypoints_wrong_type(void**) {
  em_error(R"({"annots": [{"keypoints": {"x": 1}}]})", 2, Errc::shape,
           "annots[0].keypoints is a object, expected an array");
  em_error(R"({"annots": [{"keypoints": [[1,2,1], 3]}]})", 2, Errc::shape,
           "keypoints[1] is a number, expected [x, y, c]");
}
static void test_em_row_wrong_size(void**) {
  em_error(R"({"annots": [{"keypoints": [[1,2,1],[3,4]]}]})", 2, Errc::shape,
           "keypoints[1] has 2 values, expected 3");
}
static void test_em_layout_mismatch(void**) {
  em_error(kAnnots, 25, Errc::shape, "annots[0].keypoints has 2 keypoints, the layout has 25");
}
static void test_em_element_wrong_type(void**) {
  em_error(R"({"annots": [{"keypoints": [[1,true,1],[3,4,1]]}]})", 2, Errc::shape,
           "keypoints[0][1] is a boolean, expected a number");
}

// ---------------------------------------------------------------- folders
static void test_frame_numbers(void**) {
  assert_int_equal(io::frame_number_of("cam01.0000.json"), 0);
  assert_int_equal(io::frame_number_of("cam01.0042.json"), 42);
  assert_int_equal(io::frame_number_of("Static_cam_01.00011.json"), 11);
  assert_int_equal(io::frame_number_of("video_000000000012_keypoints.json"), 12);
  assert_int_equal(io::frame_number_of("000123.json"), 123);
  assert_int_equal(io::frame_number_of("keypoints.json"), -1);
}
static void test_discover_numeric_order(void**) {
  for (int n : {10, 2, 1, 100}) write("order/f_" + std::to_string(n) + ".json", "{}");
  write("order/readme.txt", "not json");
  const auto frames = io::discover_frames((g_dir / "order").string());
  assert_int_equal(frames.size(), 4);
  assert_int_equal(frames[0].first, 1);
  assert_int_equal(frames[1].first, 2);
  assert_int_equal(frames[2].first, 10);
  assert_int_equal(frames[3].first, 100);
  assert_non_null(std::strstr(frames[2].second.c_str(), "f_10.json"));
}
static void test_discover_errors(void**) {
  write("dup/a_01.json", "{}");
  write("dup/b_1.json", "{}");
  expect([] { io::discover_frames((g_dir / "dup").string()); }, Errc::format, "same frame number 1");
  write("nonum/keypoints.json", "{}");
  expect([] { io::discover_frames((g_dir / "nonum").string()); }, Errc::format,
         "no frame number in the file name");
  fs::create_directories(g_dir / "empty");
  expect([] { io::discover_frames((g_dir / "empty").string()); }, Errc::nodata, "no .json");
  expect([] { io::discover_frames((g_dir / "absent").string()); }, Errc::io, "not a readable folder");
  expect([] { io::discover_camera_dirs((g_dir / "empty").string()); }, Errc::nodata, "no sub-folder");
}
// Cameras with different frame sets: frames are matched by number, a missing
// file or an empty people list is a missing observation.
static void test_folders_missing_observations(void**) {
  const std::string p1 = R"({"people":[{"pose_keypoints_2d":[1,2,1,3,4,1]}]})";
  write("seq/camA/a_000000000000_keypoints.json", p1);
  write("seq/camA/a_000000000001_keypoints.json", R"({"people":[]})");
  write("seq/camA/a_000000000002_keypoints.json", p1);
  write("seq/camB/b_000000000000_keypoints.json", p1);
  write("seq/camB/b_000000000002_keypoints.json", p1);
  const auto dirs = io::discover_camera_dirs((g_dir / "seq").string());
  assert_int_equal(dirs.size(), 2);
  const KeypointSequence s = io::read_keypoint_folders(dirs, 0, KeypointFormat::automatic);
  assert_int_equal(s.num_keypoints, 2);
  assert_int_equal(s.num_frames(), 3);
  assert_string_equal(s.cameras[0].c_str(), "camA");
  assert_string_equal(s.cameras[1].c_str(), "camB");
  assert_int_equal(s.people[0][0].size(), 1);
  assert_int_equal(s.people[1][0].size(), 0);  // nobody detected
  assert_int_equal(s.people[1][1].size(), 0);  // no file
  assert_int_equal(s.people[2][1].size(), 1);
  // A layout of another size: the file that disagrees is named.
  expect([&] { io::read_keypoint_folders(dirs, 25, KeypointFormat::automatic); }, Errc::shape,
         "a_000000000000_keypoints.json: people[0].pose_keypoints_2d has 2 keypoints, the layout has 25");
  // Nobody anywhere and no K given.
  write("nobody/c1/x_0.json", R"({"people":[]})");
  expect([] { io::read_keypoint_folders({(g_dir / "nobody/c1").string()}, 0, KeypointFormat::automatic); },
         Errc::nodata, "no person detected");
  // A malformed file anywhere fails the whole read with its name.
  write("seq/camB/b_000000000003_keypoints.json", R"({"people":[{"pose_keypoints_2d":[1,2]}]})");
  expect([&] { io::read_keypoint_folders(dirs, 2, KeypointFormat::automatic); }, Errc::shape,
         "b_000000000003_keypoints.json");
}
static void test_pose2sim_folders(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("pose2sim-demo");
  const std::string root = std::string(MVFIT_SHARED_DATA) + "/pose2sim-demo";
  const auto dirs = io::discover_camera_dirs(root + "/S00_P00_T01_BalancingTrial/pose");
  const KeypointSequence s = io::read_keypoint_folders(dirs, 0, KeypointFormat::automatic);
  assert_int_equal(s.num_views(), 4);
  assert_int_equal(s.num_frames(), 100);
  assert_int_equal(s.num_keypoints, 25);
  assert_string_equal(s.cameras[0].c_str(), "cam01_json");
  assert_int_equal(s.frame_numbers.front(), 0);
  assert_int_equal(s.frame_numbers.back(), 99);
  for (int f = 0; f < 100; ++f) {
    assert_true(s.people[f][0].size() >= 2);  // background person in cam01 and cam02
    assert_int_equal(s.people[f][1].size(), 2);
    assert_int_equal(s.people[f][2].size(), 1);
    assert_int_equal(s.people[f][3].size(), 1);
  }
  assert_int_equal(s.people[37][0].size(), 3);
  // The first value of cam01's first file.
  assert_true(std::fabs(s.people[0][0][0].keypoints[0] - 505.232) < 1e-9);
  const auto st = io::discover_camera_dirs(root + "/S00_P00_T00_StaticTrial/pose");
  const KeypointSequence t = io::read_keypoint_folders(st, 25, KeypointFormat::openpose);
  assert_int_equal(t.num_views(), 4);
  assert_int_equal(t.num_frames(), 12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_op_valid),
      cmocka_unit_test(test_op_no_people),
      cmocka_unit_test(test_op_empty_input),
      cmocka_unit_test(test_op_truncated),
      cmocka_unit_test(test_op_malformed),
      cmocka_unit_test(test_op_top_level_wrong_type),
      cmocka_unit_test(test_op_missing_people),
      cmocka_unit_test(test_op_people_wrong_type),
      cmocka_unit_test(test_op_person_wrong_type),
      cmocka_unit_test(test_op_missing_keypoints),
      cmocka_unit_test(test_op_keypoints_wrong_type),
      cmocka_unit_test(test_op_not_multiple_of_3),
      cmocka_unit_test(test_op_element_wrong_type),
      cmocka_unit_test(test_op_layout_mismatch),
      cmocka_unit_test(test_op_people_disagree),
      cmocka_unit_test(test_op_empty_keypoints),
      cmocka_unit_test(test_op_overflow),
      cmocka_unit_test(test_op_negative_confidence),
      cmocka_unit_test(test_file_errors),
      cmocka_unit_test(test_em_valid),
      cmocka_unit_test(test_em_empty),
      cmocka_unit_test(test_em_truncated),
      cmocka_unit_test(test_em_malformed),
      cmocka_unit_test(test_em_missing_annots),
      cmocka_unit_test(test_em_annots_wrong_type),
      cmocka_unit_test(test_em_missing_keypoints),
      cmocka_unit_test(test_em_keypoints_wrong_type),
      cmocka_unit_test(test_em_row_wrong_size),
      cmocka_unit_test(test_em_layout_mismatch),
      cmocka_unit_test(test_em_element_wrong_type),
      cmocka_unit_test(test_frame_numbers),
      cmocka_unit_test(test_discover_numeric_order),
      cmocka_unit_test(test_discover_errors),
      cmocka_unit_test(test_folders_missing_observations),
      cmocka_unit_test(test_pose2sim_folders),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, setup, teardown));
}
