// Whole-body keypoint files: OpenPose's hand and face arrays appended for the
// 137-point BODY_25_HANDS_FACE layout, and MMPose / RTMPose predictions (image
// and video forms, detection by content), each malformed case with its code.
#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "io/keypoints/keypoint_json.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

using namespace mvfit;
using io::KeypointFormat;

namespace {

// n points as a flat OpenPose array, point i = (base + i, base + i + 0.5, conf).
std::string flat(int n, double base, double conf = 0.9) {
  std::string s = "[";
  for (int i = 0; i < n; ++i)
    s += (i ? "," : "") + std::to_string(base + i) + "," + std::to_string(base + i + 0.5) + "," +
         std::to_string(conf);
  return s + "]";
}

// n points as MMPose's keypoints and keypoint_scores members.
std::string instance(int n, double base, const std::string& extra = "") {
  std::string k = "[", c = "[";
  for (int i = 0; i < n; ++i) {
    k += std::string(i ? "," : "") + "[" + std::to_string(base + i) + "," + std::to_string(base + 2 * i) + "]";
    c += std::string(i ? "," : "") + "0.75";
  }
  return "{\"keypoints\":" + k + "],\"keypoint_scores\":" + c + "],\"bbox\":[[0,0,10,10]],\"bbox_score\":0.9" +
         extra + "}";
}

void expect_error(const std::function<void()>& f, Errc code, const char* needle) {
  try {
    f();
  } catch (const Error& e) {
    if (e.code() != code || !std::strstr(e.what(), needle))
      fail_msg("got code %d '%s', wanted %d with '%s'", static_cast<int>(e.code()), e.what(),
               static_cast<int>(code), needle);
    return;
  }
  fail_msg("no error, wanted '%s'", needle);
}

std::vector<Person2D> parse(const std::string& text, int k, KeypointFormat f = KeypointFormat::automatic) {
  return io::parse_keypoint_json(text, "t.json", k, f);
}

}  // namespace

static void test_openpose_hands_face_appended(void**) {
  const std::string doc = "{\"people\":[{\"pose_keypoints_2d\":" + flat(25, 0) +
                          ",\"hand_left_keypoints_2d\":" + flat(21, 100) +
                          ",\"hand_right_keypoints_2d\":" + flat(21, 200) +
                          ",\"face_keypoints_2d\":" + flat(70, 300, 0.5) + "}]}";
  const auto people = parse(doc, 137);
  assert_int_equal(people.size(), 1);
  const std::vector<double>& kp = people[0].keypoints;
  assert_int_equal(kp.size(), 3 * 137);
  assert_true(kp[3 * 24] == 24.0);           // last body point
  assert_true(kp[3 * 25] == 100.0);          // left hand root
  assert_true(kp[3 * 46 + 1] == 200.5);      // right hand root, y
  assert_true(kp[3 * 136] == 369.0 && kp[3 * 136 + 2] == 0.5);  // last face point (a pupil)
  // The body-only layout reads the same file as its 25 points.
  assert_int_equal(parse(doc, 25)[0].keypoints.size(), 75);
}

static void test_openpose_missing_parts_are_undetected(void**) {
  // No face key, an empty right hand: zeros (confidence 0), as OpenPose writes undetected parts.
  const std::string doc = "{\"people\":[{\"pose_keypoints_2d\":" + flat(25, 0) +
                          ",\"hand_left_keypoints_2d\":" + flat(21, 100) + ",\"hand_right_keypoints_2d\":[]}]}";
  const auto kp = parse(doc, 137)[0].keypoints;
  assert_int_equal(kp.size(), 3 * 137);
  for (int k = 46; k < 137; ++k) assert_true(kp[3 * k + 2] == 0.0);
  assert_true(kp[3 * 45 + 2] > 0.0);
}

static void test_openpose_whole_errors(void**) {
  const std::string body = "{\"people\":[{\"pose_keypoints_2d\":" + flat(25, 0);
  expect_error([&] { parse(body + ",\"hand_left_keypoints_2d\":" + flat(20, 0) + "}]}", 137); },
               Errc::shape, "hand_left_keypoints_2d has 20 keypoints, expected 21");
  expect_error([&] { parse(body + ",\"face_keypoints_2d\":[1,2]}]}", 137); }, Errc::shape,
               "face_keypoints_2d has 2 values, not a multiple of 3");
  expect_error([&] { parse(body + ",\"hand_right_keypoints_2d\":{}}]}", 137); }, Errc::shape,
               "hand_right_keypoints_2d is a object");
  expect_error([&] { parse(body + ",\"face_keypoints_2d\":" + flat(70, 0, -1) + "}]}", 137); },
               Errc::format, "is negative");
  expect_error([&] { parse(body + ",\"face_keypoints_2d\":[NaN,1,1]}]}", 137); }, Errc::nonfinite, "NaN");
  const std::string cut = body + ",\"hand_left_keypoints_2d\":" + flat(21, 0);
  expect_error([&] { parse(cut.substr(0, cut.size() - 7), 137); }, Errc::truncated, "ends early");
}

static void test_mmpose_image_forms(void**) {
  // demo --save-predictions on an image, and MMPoseInferencer's list of instances.
  const std::string a = "{\"meta_info\":{\"dataset_name\":\"coco_wholebody\"},\"instance_info\":[" +
                        instance(133, 10) + "," + instance(133, 50, ",\"track_id\":4") + "]}";
  const std::string b = "[" + instance(133, 10) + "]";
  for (const std::string* doc : {&a, &b}) {
    const auto people = parse(*doc, 133);
    assert_int_equal(people[0].keypoints.size(), 3 * 133);
    assert_true(people[0].keypoints[3 * 7] == 17.0 && people[0].keypoints[3 * 7 + 1] == 24.0);
    assert_true(people[0].keypoints[3 * 132 + 2] == 0.75);
  }
  assert_int_equal(parse(a, 0).size(), 2);
  assert_int_equal(parse(a, 0)[1].id, 4);
  // Forced, and an empty detection list.
  assert_int_equal(parse(b, 133, KeypointFormat::mmpose).size(), 1);
  assert_int_equal(parse("{\"instance_info\":[]}", 136).size(), 0);
}

static void test_mmpose_video_frames(void**) {
  const std::string doc = "{\"meta_info\":{},\"instance_info\":[{\"frame_id\":1,\"instances\":[" +
                          instance(17, 0) + "]},{\"frame_id\":2,\"instances\":[]},{\"frame_id\":5,\"instances\":[" +
                          instance(17, 1) + "," + instance(17, 2) + "]}]}";
  const auto frames = io::parse_mmpose_frames(doc, "v.json", 17);
  assert_int_equal(frames.size(), 3);
  assert_int_equal(frames[2].frame, 5);
  assert_int_equal(frames[2].people.size(), 2);
  assert_int_equal(frames[1].people.size(), 0);
  // One file is one frame for the per-frame readers.
  expect_error([&] { parse(doc, 17); }, Errc::format, "holds 3 frames");
}

static void test_mmpose_errors(void**) {
  const std::string one = instance(17, 0);
  expect_error([&] { parse("[" + one + "]", 133); }, Errc::shape, "has 17 keypoints, the layout has 133");
  expect_error([&] { parse("{\"instance_info\":[{\"keypoints\":[[1,2]],\"keypoint_scores\":[0.5,0.5]}]}", 0); },
               Errc::shape, "2 scores for 1 keypoints");
  expect_error([&] { parse("{\"instance_info\":[{\"keypoints\":[[1,2,3]],\"keypoint_scores\":[0.5]}]}", 0); },
               Errc::shape, "expected 2 (x, y)");
  expect_error([&] { parse("{\"instance_info\":[{\"keypoints\":[[1,2]]}]}", 0); }, Errc::missing,
               "no \"keypoint_scores\"");
  expect_error([&] { parse("{\"instance_info\":[{\"keypoints\":[[NaN,2]],\"keypoint_scores\":[1]}]}", 0); },
               Errc::nonfinite, "NaN");
  expect_error([&] { parse("{\"instance_info\":[{\"keypoints\":[[1,2]],\"keypoint_scores\":[-Infinity]}]}", 0); },
               Errc::nonfinite, "Infinity");
  expect_error([&] { parse("{\"instance_info\":[{\"keypoints\":[[1,\"x\"]],\"keypoint_scores\":[1]}]}", 0); },
               Errc::shape, "expected a number");
  expect_error([&] { parse("{\"instance_info\":{}}", 0); }, Errc::format, "instance_info is a object");
  expect_error([&] { parse("{\"meta_info\":{}}", 0, KeypointFormat::mmpose); }, Errc::missing, "instance_info");
  const std::string doc = "{\"instance_info\":[" + one + "]}";
  expect_error([&] { parse(doc.substr(0, doc.size() / 2), 17); }, Errc::truncated, "ends early");
  expect_error([&] {
    io::parse_mmpose_frames("[{\"frame_id\":3,\"instances\":[]},{\"frame_id\":2,\"instances\":[]}]", "v", 0);
  }, Errc::format, "does not follow");
  expect_error([&] { io::parse_mmpose_frames("[{\"frame_id\":3,\"instances\":[]}," + one + "]", "v", 0); },
               Errc::format, "is not a frame");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_openpose_hands_face_appended),
      cmocka_unit_test(test_openpose_missing_parts_are_undetected),
      cmocka_unit_test(test_openpose_whole_errors),
      cmocka_unit_test(test_mmpose_image_forms),
      cmocka_unit_test(test_mmpose_video_frames),
      cmocka_unit_test(test_mmpose_errors),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
