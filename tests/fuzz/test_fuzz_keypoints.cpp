// Mutation fuzzing of the 2D keypoint readers through the C API (fuzz.hpp):
// mvfit_keypoints_read_file on OpenPose (body only, and the 137-keypoint
// body + hands + face form), EasyMocap and MMPose files, format detected and
// forced; and mvfit_keypoint_sequence_read / mvfit_keypoint_index_open + _read
// on two camera folders of two frames, one file of which is the mutant. Seeds
// are written here.
#include <cmath>
#include <filesystem>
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

// k keypoints as a flat list (OpenPose) or as [x, y, c] / [x, y] rows.
std::string points(int k, int person, bool rows, bool with_c = true) {
  std::string s = "[";
  for (int i = 0; i < k; ++i) {
    const std::string x = std::to_string(100 + 37 * i + 400 * person) + "." + std::to_string(i % 10);
    const std::string y = std::to_string(900 - 23 * i) + ".25";
    const std::string c = i % 7 == 6 ? "0" : "0." + std::to_string(50 + i % 50);
    std::string p = x + ", " + y + (with_c ? ", " + c : "");
    s += (i ? ", " : "") + (rows ? "[" + p + "]" : p);
  }
  return s + "]";
}

std::string openpose(bool whole) {
  std::string s = "{\"version\": 1.3, \"people\": [";
  for (int p = 0; p < 2; ++p) {
    s += std::string(p ? ",\n" : "\n") + "{\"person_id\": [-1], \"pose_keypoints_2d\": " + points(25, p, false);
    s += ", \"face_keypoints_2d\": " + (whole ? points(70, p, false) : std::string("[]"));
    s += ", \"hand_left_keypoints_2d\": " + (whole ? points(21, p, false) : std::string("[]"));
    s += ", \"hand_right_keypoints_2d\": " + (whole ? points(21, p, false) : std::string("[]")) + "}";
  }
  return s + "]}\n";
}

std::string easymocap() {
  std::string s = "{\"filename\": \"images/01/000000.jpg\", \"height\": 1080, \"width\": 1920, \"annots\": [";
  for (int p = 0; p < 2; ++p)
    s += std::string(p ? ",\n" : "\n") + "{\"personID\": " + std::to_string(p) +
         ", \"bbox\": [10.0, 20.0, 300.0, 900.0, 0.9], \"keypoints\": " + points(25, p, true) +
         ", \"isKeyframe\": false}";
  return s + "]}\n";
}

std::string mmpose() {
  std::string s = "{\"meta_info\": {\"dataset_name\": \"coco\"}, \"instance_info\": [";
  for (int p = 0; p < 2; ++p) {
    std::string scores = "[";
    for (int i = 0; i < 17; ++i) scores += (i ? ", 0.8" : "0.7");
    s += std::string(p ? ",\n" : "\n") + "{\"keypoints\": " + points(17, p, true, false) +
         ", \"keypoint_scores\": " + scores + "], \"bbox\": [[1.0, 2.0, 300.0, 600.0]], \"bbox_score\": 0.95}";
  }
  return s + "]}\n";
}

// Reads a file as a caller does (size, then fill); the values must be finite.
int read_file(const std::string& path, const mvfit_keypoint_read_options* opts) {
  uint32_t people = 0, k = 0;
  int rc = mvfit_keypoints_read_file(nullptr, 0, &people, &k, path.c_str(), opts);
  if (rc == MVFIT_EBUFSIZE) {
    std::vector<double> out(size_t(people) * k * 3);
    rc = mvfit_keypoints_read_file(out.data(), out.size(), &people, &k, path.c_str(), opts);
    assert_int_equal(rc, 0);  // the sizes the first call gave hold the file
    for (double v : out) assert_true(std::isfinite(v));
  }
  return rc;
}

void fuzz_file(const std::string& name, const std::string& seed, int format, uint32_t k, unsigned rng) {
  fuzz::Tally tally("keypoints " + name);
  const std::string path = fuzz::scratch() + "/" + name + ".json";
  mvfit_keypoint_read_options detected = MVFIT_KEYPOINT_READ_OPTIONS_INIT, forced = detected;
  forced.format = format;
  forced.num_keypoints = k;
  run_case(tally, path, seed, [&](const std::string& p) { return read_file(p, &forced); });
  assert_int_equal(tally.count(MVFIT_EBUFSIZE) + tally.count(0), 1);
  fuzz::Mutator mutate(rng, true);
  for (int r = 0; r < 1500; ++r)
    run_case(tally, path, mutate(seed), [&](const std::string& p) { return read_file(p, r % 2 ? &forced : &detected); });
  for (const auto& t : fuzz::truncations(seed, seed.size() / 300 + 1))
    run_case(tally, path, t, [&](const std::string& p) { return read_file(p, &forced); });
  tally.print();
  assert_true(tally.count(0) > 20 && tally.count(MVFIT_EFORMAT) > 20);
}

void test_openpose(void**) { fuzz_file("openpose", openpose(false), MVFIT_KEYPOINTS_OPENPOSE, 0, 601); }
void test_openpose_whole(void**) { fuzz_file("openpose137", openpose(true), MVFIT_KEYPOINTS_OPENPOSE, 137, 602); }
void test_easymocap(void**) { fuzz_file("easymocap", easymocap(), MVFIT_KEYPOINTS_EASYMOCAP, 25, 603); }
void test_mmpose(void**) { fuzz_file("mmpose", mmpose(), MVFIT_KEYPOINTS_MMPOSE, 17, 604); }

// A loaded sequence must answer its queries and copy out every frame.
void use_sequence(mvfit_keypoint_sequence* seq, size_t views) {
  size_t v = 0, frames = 0;
  uint32_t k = 0;
  assert_int_equal(mvfit_keypoint_sequence_num_views(&v, seq), 0);
  assert_int_equal(mvfit_keypoint_sequence_num_frames(&frames, seq), 0);
  assert_int_equal(mvfit_keypoint_sequence_num_keypoints(&k, seq), 0);
  assert_int_equal(v, views);
  std::vector<double> frame(views * k * 3);
  for (size_t f = 0; f < frames; ++f) {
    assert_int_equal(mvfit_keypoint_sequence_frame(frame.data(), frame.size(), seq, f, nullptr), 0);
    for (double x : frame) assert_true(std::isfinite(x));
  }
}

// Two camera folders of two frames; the mutant is cam2's second frame, an
// OpenPose, EasyMocap or MMPose file in turn. The whole-sequence reader and the
// index must agree on the outcome.
void test_sequences(void**) {
  const std::string root = fuzz::scratch() + "/take";
  const std::string dirs[2] = {root + "/cam1", root + "/cam2"};
  for (const auto& d : dirs) std::filesystem::create_directories(d);
  const std::string seeds[3] = {openpose(false), easymocap(), mmpose()};
  fuzz::Tally tally("keypoint folders");
  fuzz::Mutator mutate(605, true);
  const char* const paths[2] = {dirs[0].c_str(), dirs[1].c_str()};
  for (int r = 0; r < 900; ++r) {
    const std::string& seed = seeds[r % 3];  // K differs (25 / 17): cam1 holds the same format
    for (const auto& d : dirs) fuzz::spit(d + "/000000.json", seed);
    fuzz::spit(dirs[0] + "/000001.json", seed);
    run_case(tally, dirs[1] + "/000001.json", r < 3 ? seed : mutate(seed), [&](const std::string&) {
      mvfit_keypoint_sequence* seq = nullptr;
      const int rc = mvfit_keypoint_sequence_read(&seq, paths, 2, nullptr);
      if (rc == 0) use_sequence(seq, 2);
      else assert_null(seq);
      mvfit_keypoint_sequence_free(seq);
      mvfit_keypoint_index* index = nullptr;
      const int opened = mvfit_keypoint_index_open(&index, paths, 2, nullptr);
      assert_int_equal(opened, 0);  // K comes from cam1's intact first file
      size_t frames = 0;
      assert_int_equal(mvfit_keypoint_index_num_frames(&frames, index), 0);
      mvfit_keypoint_sequence* part = nullptr;
      const int read = mvfit_keypoint_index_read(&part, index, 0, frames);
      if (read == 0) use_sequence(part, 2);
      mvfit_keypoint_sequence_free(part);
      mvfit_keypoint_index_free(index);
      assert_int_equal(read, rc);
      return rc;
    });
    if (r < 3) assert_int_equal(tally.count(0), r + 1);  // the seeds load
  }
  tally.print();
  assert_true(tally.count(0) > 20 && tally.count(MVFIT_EFORMAT) > 20);
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {cmocka_unit_test(test_openpose), cmocka_unit_test(test_openpose_whole),
                              cmocka_unit_test(test_easymocap), cmocka_unit_test(test_mmpose),
                              cmocka_unit_test(test_sequences)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
