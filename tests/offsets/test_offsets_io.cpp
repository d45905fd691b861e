// White-box tests of io/offsets: ground truth as JSON (Shelf's file as
// shipped, units, nulls, first_frame) and CSV, every malformed input giving its
// own error code and a message naming the spot; offsets files round trip
// exactly; joint-map files.
// The project headers come before cmocka.h, whose fail() macro would clash
// with mvfit::fail.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/common/error.hpp"
#include "io/offsets/offsets_file.hpp"
#include "io/offsets/truth_io.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/shared_data.hpp"

using namespace mvfit;
using namespace mvfit::io;

namespace {

// The error of f(), or ok; the message must name `needle` when given.
template <class F>
int code_of(F&& f, const char* needle = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (needle && !std::strstr(e.what(), needle)) {
      std::printf("message '%s' does not name '%s'\n", e.what(), needle);
      return 1;
    }
    return static_cast<int>(e.code());
  }
  return 0;
}

int truth_json(const std::string& text, const char* needle = nullptr) {
  return code_of([&] { parse_truth_json(text, "t.json"); }, needle);
}
int truth_csv(const std::string& text, const char* needle = nullptr) {
  return code_of([&] { parse_truth_csv(text, "t.csv"); }, needle);
}

constexpr int kOk = 0;
constexpr int E(Errc c) { return static_cast<int>(c); }

void test_truth_json(void**) {
  const offsets::Truth t = parse_truth_json(
      R"({"joints": ["a", "b"], "units": "mm", "up": "-y", "first_frame": 300,
          "frames": [{"7": [[1000, 2000, 3000], null]}, {}, {"7": [[0, 0, 0], [1, 2, 3]], "x": [[4, 5, 6], [7, 8, 9]]}]})",
      "t.json");
  assert_int_equal(t.num_joints(), 2);
  assert_int_equal(t.people.size(), 2);
  assert_string_equal(t.people[0].c_str(), "7");
  assert_string_equal(t.up.c_str(), "-y");
  assert_int_equal(t.first_frame, 300);
  assert_int_equal(t.end_frame(), 303);
  const MatX3 p = t.points(300, 0);
  assert_true(p(0, 0) == 1.0 && p(0, 1) == 2.0 && p(0, 2) == 3.0);  // mm -> m
  assert_true(std::isnan(p(1, 0)));                                  // null: not annotated
  assert_true(std::isnan(t.points(301, 0)(0, 0)));                   // absent from the frame
  assert_true(std::isnan(t.points(299, 0)(0, 0)));                   // outside the take
  assert_true(std::abs(t.points(302, 1)(1, 2) - 0.009) < 1e-15);
}

void test_truth_json_errors(void**) {
  const std::string ok = R"("joints": ["a"], "units": "m", "frames": [{"0": [[1, 2, 3]]}])";
  assert_int_equal(truth_json("{" + ok + "}"), kOk);
  assert_int_equal(truth_json(""), E(Errc::format));
  assert_int_equal(truth_json("{" + ok), E(Errc::truncated));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": [{"0": [[1, 2)"), E(Errc::truncated));
  assert_int_equal(truth_json("[1, 2]"), E(Errc::format));
  assert_int_equal(truth_json(R"({"units": "m", "frames": []})", "joints"), E(Errc::missing));
  assert_int_equal(truth_json(R"({"joints": ["a"], "frames": []})", "units"), E(Errc::missing));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m"})", "frames"), E(Errc::missing));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "inch", "frames": [{}]})", "inch"), E(Errc::units));
  assert_int_equal(truth_json(R"({"joints": ["a", "a"], "units": "m", "frames": [{}]})", "twice"), E(Errc::format));
  assert_int_equal(truth_json(R"({"joints": [], "units": "m", "frames": [{}]})"), E(Errc::shape));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": []})", "empty"), E(Errc::nodata));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": [{}, {}]})", "nobody"), E(Errc::nodata));
  // Wrong shapes: a person without one row per joint, a row of 2, a string coordinate.
  assert_int_equal(truth_json(R"({"joints": ["a", "b"], "units": "m", "frames": [{"0": [[1, 2, 3]]}]})", "frames[0][\"0\"]"),
                   E(Errc::shape));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": [{"0": [[1, 2]]}]})", "joint 0"), E(Errc::shape));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": [{"0": [[1, "2", 3]]}]})"), E(Errc::shape));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": [[1]]})"), E(Errc::format));
  // JSON has no NaN: the literal (Python's json writes it) is named as a non-finite
  // value, as is an overflowing number.
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": [{"0": [[NaN, 2, 3]]}]})", "NaN"),
                   E(Errc::nonfinite));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "frames": [{"0": [[1e999, 2, 3]]}]})"), E(Errc::nonfinite));
  assert_int_equal(truth_json(R"({"joints": ["a"], "units": "m", "up": "w", "frames": [{"0": [[1, 2, 3]]}]})"), E(Errc::format));
  assert_int_equal(code_of([] { read_truth("/nonexistent/truth.json", TruthFormat::automatic); }, "/nonexistent"),
                   E(Errc::io));
  assert_int_equal(code_of([] { read_truth("truth.txt", TruthFormat::automatic); }, ".json or .csv"), E(Errc::format));
}

void test_truth_csv(void**) {
  const offsets::Truth t = parse_truth_csv(
      "# units: cm\n# up: z\nframe,person,joint,x,y,z\n5,A,knee,100,0,0\n3,A,hip,1,2,3\n3,B,knee,4,5,6\n\n", "t.csv");
  assert_int_equal(t.num_joints(), 2);
  assert_string_equal(t.joints[0].c_str(), "knee");
  assert_int_equal(t.first_frame, 3);
  assert_int_equal(t.end_frame(), 6);
  assert_string_equal(t.up.c_str(), "z");
  assert_true(t.points(5, 0)(0, 0) == 1.0);
  assert_true(std::isnan(t.points(5, 0)(1, 0)));
  assert_true(std::abs(t.points(3, 0)(1, 2) - 0.03) < 1e-15);
  assert_true(std::isnan(t.points(4, 0)(0, 0)));
  const offsets::Truth u = parse_truth_csv("frame,joint,x,y,z\n0,a,1,2,3\n", "u.csv");
  assert_string_equal(u.people[0].c_str(), "0");
  assert_true(u.points(0, 0)(0, 1) == 2.0);

  assert_int_equal(truth_csv("0,a,1,2,3\n", "header"), E(Errc::format));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n", "no data"), E(Errc::nodata));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,a,1,2\n", "t.csv:2"), E(Errc::shape));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,a,1,2,3,4\n"), E(Errc::shape));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,a,nan,2,3\n", "nan"), E(Errc::nonfinite));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,a,inf,2,3\n"), E(Errc::nonfinite));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,a,1x,2,3\n", "1x"), E(Errc::format));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0.5,a,1,2,3\n"), E(Errc::format));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,a,1,2,3\n0,a,1,2,3\n", "line 2"), E(Errc::format));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,,1,2,3\n"), E(Errc::format));
  assert_int_equal(truth_csv("# units: ft\nframe,joint,x,y,z\n0,a,1,2,3\n"), E(Errc::units));
  assert_int_equal(truth_csv("frame,joint,x,y,z\n0,a,1,2,3\n99999999999,a,1,2,3\n", "span"), E(Errc::format));
}

// Shelf's ground truth as shipped in ../shared loads.
void test_shelf_file(void**) {
  MVFIT_SKIP_WITHOUT_SHARED_DATA("shelf/ground_truth.json");
  const offsets::Truth t =
      read_truth(std::string(MVFIT_SHARED_DATA) + "/shelf/ground_truth.json", TruthFormat::automatic);
  assert_int_equal(t.num_joints(), 15);
  assert_string_equal(t.joints[14].c_str(), "pelvis");
  assert_int_equal(t.frames.size(), 301);
  assert_int_equal(t.people.size(), 4);
  assert_string_equal(t.up.c_str(), "z");
  const int a0 = t.find_person("0");
  const MatX3 p = t.points(0, a0);
  // Shelf's pelvis is the midpoint of its hips (to the file's 1e-6 m rounding).
  for (int c = 0; c < 3; ++c) assert_true(std::abs(p(14, c) - 0.5 * (p(2, c) + p(3, c))) < 1e-6);
}

void test_offsets_round_trip(void**) {
  offsets::Offsets o;
  o.layout = "BODY_25";
  o.model = "mannequin";
  o.note = "test \"quoted\" note";
  o.entries.push_back({offsets::parse_point("joint:left_hip", "t"), 0, {0.1 / 3, -2.0 / 7, 1e-17}, 150, 0.061, 0.034});
  o.entries.push_back({offsets::parse_point("keypoint:Neck", "t"), 9, {-1.0 / 9, 0, 5.0 / 11}, 0, 0, 0});
  const std::string text = format_offsets(o);
  const offsets::Offsets r = parse_offsets(text, "o.json");
  assert_string_equal(r.layout.c_str(), "BODY_25");
  assert_string_equal(r.note.c_str(), o.note.c_str());
  assert_int_equal(r.entries.size(), 2);
  for (size_t i = 0; i < 2; ++i) {
    assert_true(r.entries[i].point == o.entries[i].point);
    assert_int_equal(r.entries[i].frame_joint, o.entries[i].frame_joint);
    for (int c = 0; c < 3; ++c) assert_true(r.entries[i].offset[c] == o.entries[i].offset[c]);  // bit-exact
    assert_int_equal(r.entries[i].samples, o.entries[i].samples);
    assert_true(r.entries[i].rms_before == o.entries[i].rms_before);
  }
  const auto doc = [](const std::string& entries, const char* units = "m", const char* format = "mvfit-offsets-1") {
    return std::string("{\"format\": \"") + format + "\", \"units\": \"" + units + "\", \"layout\": \"BODY_25\", \"offsets\": [" +
           entries + "]}";
  };
  const std::string good = R"({"point": "joint:neck", "frame_joint": "spine3", "offset": [0, 0.05, 0]})";
  auto off = [](const std::string& s, const char* needle = nullptr) {
    return code_of([&] { parse_offsets(s, "o.json"); }, needle);
  };
  assert_int_equal(off(doc(good)), kOk);
  assert_int_equal(off(doc(good, "cm"), "units"), E(Errc::units));
  assert_int_equal(off(doc(good, "m", "mvfit-frame-1"), "mvfit-offsets-1"), E(Errc::format));
  assert_int_equal(off(R"({"format": "mvfit-offsets-1", "units": "m"})", "offsets"), E(Errc::missing));
  assert_int_equal(off(doc(good + "," + good), "two offsets"), E(Errc::inval));
  assert_int_equal(off(doc(R"({"point": "joint:nek", "frame_joint": "spine3", "offset": [0, 0, 0]})"), "nek"),
                   E(Errc::notfound));
  assert_int_equal(off(doc(R"({"point": "joint:neck", "frame_joint": "spine9", "offset": [0, 0, 0]})"), "spine9"),
                   E(Errc::notfound));
  assert_int_equal(off(doc(R"({"point": "joint:neck", "frame_joint": "spine3", "offset": [0, 0]})")), E(Errc::shape));
  assert_int_equal(off(doc(R"({"point": "joint:neck", "frame_joint": "spine3"})"), "offset"), E(Errc::missing));
  assert_int_equal(off(doc(R"({"point": "joint:neck", "frame_joint": "spine3", "offset": [0, 0, 1e999]})")), E(Errc::nonfinite));
  assert_int_equal(off(doc(good).substr(0, 60)), E(Errc::truncated));
}

void test_joint_map_file(void**) {
  const offsets::JointMap m = parse_joint_map(
      R"({"format": "mvfit-joint-map-1", "name": "mine", "joints": [{"truth": "hip", "point": "keypoint:LHip"},
          {"truth": "pelvis", "midpoint": ["joint:left_hip", "joint:right_hip"]}]})",
      "m.json");
  assert_string_equal(m.name.c_str(), "mine");
  assert_int_equal(m.entries.size(), 2);
  assert_int_equal(m.entries[1].points.size(), 2);
  auto map = [](const std::string& joints, const char* needle = nullptr) {
    return code_of([&] { parse_joint_map(R"({"format": "mvfit-joint-map-1", "joints": [)" + joints + "]}", "m.json"); },
                   needle);
  };
  assert_int_equal(map(R"({"truth": "a", "point": "joint:neck", "midpoint": ["joint:neck", "joint:head"]})", "exactly one"),
                   E(Errc::format));
  assert_int_equal(map(R"({"truth": "a", "point": "bone:neck"})", "bone:neck"), E(Errc::inval));
  assert_int_equal(map(R"({"truth": "a", "point": "joint:nek"})", "nek"), E(Errc::notfound));
  assert_int_equal(map(R"({"truth": "a", "point": "joint:neck"}, {"truth": "a", "point": "joint:head"})", "twice"),
                   E(Errc::inval));
  assert_int_equal(map(R"({"truth": "a", "midpoint": ["joint:neck"]})"), E(Errc::shape));
  assert_int_equal(map(""), E(Errc::inval));
  assert_int_equal(map(R"({"point": "joint:neck"})", "truth"), E(Errc::missing));
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_truth_json),       cmocka_unit_test(test_truth_json_errors),
      cmocka_unit_test(test_truth_csv),        cmocka_unit_test(test_shelf_file),
      cmocka_unit_test(test_offsets_round_trip), cmocka_unit_test(test_joint_map_file),
  };
  return mvfit_test_exit(cmocka_run_group_tests(tests, nullptr, nullptr));
}
