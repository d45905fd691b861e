// Mutation fuzzing of the ground-truth and shift-vector readers through the C
// API (fuzz.hpp): mvfit_truth_load (JSON and CSV, format by extension and
// forced), mvfit_offsets_load and mvfit_joint_map_load. Seeds (written here)
// follow docs/offsets.md.
#include <cmath>
#include <functional>
#include <string>
#include <utility>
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

const char* kTruthJson =
    "{\"joints\": [\"right_ankle\", \"right_knee\", \"pelvis\"], \"units\": \"mm\", \"up\": \"z\",\n"
    " \"first_frame\": 10,\n"
    " \"frames\": [{\"0\": [[100.5, 200.25, 30.0], null, [4.0, 5.0, 900.0]],\n"
    "             \"7\": [[-100.0, 2.0, 3.0], [1.0, 2.0, 450.0], [0.0, 0.0, 950.0]]},\n"
    "            {},\n"
    "            {\"0\": [[101.0, 201.0, 31.0], [1.5, 2.5, 451.0], [4.5, 5.5, 901.0]]}]}\n";

const char* kTruthCsv =
    "# units: mm\n"
    "# up: z\n"
    "frame,person,joint,x,y,z\n"
    "10,0,right_ankle,100.5,200.25,30\n"
    "10,0,pelvis,4,5,900\n"
    "10,7,right_knee,1,2,450\n"
    "12,0,right_ankle,101,201,31\n"
    "12,0,right_knee,1.5,2.5,451\n"
    "12,0,pelvis,4.5,5.5,901\n";

const char* kOffsets =
    "{\"format\": \"mvfit-offsets-1\", \"units\": \"m\", \"layout\": \"BODY_25\", \"model\": \"mannequin\",\n"
    " \"note\": \"fuzz seed\",\n"
    " \"offsets\": [{\"point\": \"joint:left_hip\", \"frame_joint\": \"pelvis\", \"offset\": [0.037, -0.020, 0.020],\n"
    "              \"samples\": 150, \"rms_before\": 0.0585, \"rms_after\": 0.0353},\n"
    "             {\"point\": \"keypoint:LHip\", \"frame_joint\": \"left_hip\", \"offset\": [0.01, 0.0, -0.005],\n"
    "              \"samples\": 12, \"rms_before\": 0.02, \"rms_after\": 0.01}]}\n";

const char* kJointMap =
    "{\"format\": \"mvfit-joint-map-1\", \"name\": \"fuzz map\", \"joints\": [\n"
    "  {\"truth\": \"right_hip\", \"point\": \"joint:right_hip\"},\n"
    "  {\"truth\": \"nose\", \"point\": \"keypoint:Nose\"},\n"
    "  {\"truth\": \"pelvis\", \"midpoint\": [\"joint:left_hip\", \"joint:right_hip\"]}]}\n";

using Loader = std::function<int(const std::string&)>;

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  assert_true(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

// Mutants then every truncation of seed, each through one of the loaders in turn.
// regressions: inputs a past run found, with the code each must now give.
void fuzz_text(const std::string& name, const std::string& seed, const std::string& ext,
               const std::vector<Loader>& loaders, int rounds, unsigned rng,
               const std::vector<std::pair<std::string, int>>& regressions = {}) {
  fuzz::Tally tally(name);
  std::string file = name;
  for (char& c : file) c = c == ' ' ? '_' : c;
  const std::string path = fuzz::scratch() + "/" + file + ext;
  for (const auto& load : loaders) run_case(tally, path, seed, load);
  assert_int_equal(tally.count(0), int(loaders.size()));  // the seed loads
  fuzz::Mutator mutate(rng, true);
  for (int r = 0; r < rounds; ++r) run_case(tally, path, mutate(seed), loaders[size_t(r) % loaders.size()]);
  for (const auto& t : fuzz::truncations(seed, 1)) run_case(tally, path, t, loaders[0]);
  for (const auto& [bytes, code] : regressions)
    for (const auto& load : loaders) {
      fuzz::Tally one(name + " regression");
      run_case(one, path, bytes, load);
      assert_int_equal(one.count(code), 1);
    }
  tally.print();
  assert_true(tally.count(0) > 20 && tally.count(MVFIT_EFORMAT) > 20);
}

int use_truth(int rc, mvfit_truth* const& truth) {  // by reference: read after the load
  if (rc != 0) {
    assert_null(truth);
    return rc;
  }
  size_t joints = 0, people = 0, rows = 0;
  int64_t first = 0, end = 0;
  const char *up = nullptr, *id = nullptr, *joint = nullptr;
  assert_int_equal(mvfit_truth_num_joints(&joints, truth), 0);
  assert_int_equal(mvfit_truth_num_people(&people, truth), 0);
  assert_true(joints > 0 && people > 0);
  assert_int_equal(mvfit_truth_joint_name(&joint, truth, joints - 1), 0);
  assert_int_equal(mvfit_truth_person_id(&id, truth, 0), 0);
  assert_int_equal(mvfit_truth_frames(&first, &end, &up, truth), 0);
  assert_true(end > first);
  std::vector<double> xyz(3 * joints);
  assert_int_equal(mvfit_truth_points(xyz.data(), joints, &rows, truth, first, id), 0);
  assert_int_equal(rows, joints);
  for (double v : xyz) assert_false(std::isinf(v));  // NaN: not annotated
  mvfit_truth_free(truth);
  return 0;
}

// A truth file through mvfit_truth_load, the format by extension and forced.
void fuzz_truth(const std::string& name, const std::string& seed, const std::string& ext,
                int32_t format, unsigned rng, const std::vector<std::pair<std::string, int>>& regressions) {
  mvfit_truth_load_options forced = MVFIT_TRUTH_LOAD_OPTIONS_INIT;
  forced.format = format;
  auto loader = [](const mvfit_truth_load_options* opts) -> Loader {
    return [opts](const std::string& p) {
      mvfit_truth* t = nullptr;
      return use_truth(mvfit_truth_load(&t, p.c_str(), opts), t);
    };
  };
  fuzz_text(name, seed, ext, {loader(nullptr), loader(&forced)}, 3000, rng, regressions);
}

void test_truth_json(void**) {
  fuzz_truth("truth json", kTruthJson, ".json", MVFIT_TRUTH_JSON, 701,
             // Found here: a person id or joint name with a NUL byte loaded, but the C
             // API hands names out as C strings, so mvfit_truth_points could not find
             // the person mvfit_truth_person_id named.
             {{replace(kTruthJson, "\"7\"", "\"\\u0000\""), MVFIT_EFORMAT},
              {replace(kTruthJson, "\"pelvis\"", "\"pel\\u0000vis\""), MVFIT_EFORMAT},
              // first_frame + the frame count overflowed int64 (mvfit_truth_frames' end).
              {replace(kTruthJson, "10,", "9223372036854775807,"), MVFIT_EFORMAT}});
}

void test_truth_csv(void**) {
  fuzz_truth("truth csv", kTruthCsv, ".csv", MVFIT_TRUTH_CSV, 702,
             {{replace(kTruthCsv, "10,7,", std::string("10,\0,", 5)), MVFIT_EFORMAT},
              {replace(kTruthCsv, "10,0,pelvis", std::string("10,0,p\0lvis", 11)), MVFIT_EFORMAT},
              // The span of frame numbers (last - first) overflowed int64 and passed the span check.
              {replace(replace(kTruthCsv, "12,0,right_ankle", "9223372036854775807,0,right_ankle"),
                       "10,0,right_ankle", "-5,0,right_ankle"),
               MVFIT_EFORMAT}});
}

void test_offsets(void**) {
  fuzz_text("offsets", kOffsets, ".json",
            {[](const std::string& p) {
              mvfit_offsets* o = nullptr;
              const int rc = mvfit_offsets_load(&o, p.c_str());
              if (rc != 0) {
                assert_null(o);
                return rc;
              }
              size_t n = 0;
              const char* layout = nullptr;
              assert_int_equal(mvfit_offsets_count(&n, o), 0);
              assert_int_equal(mvfit_offsets_layout_name(&layout, o), 0);
              assert_non_null(layout);
              for (size_t i = 0; i < n; ++i) {
                mvfit_offset_info info{};
                info.version = MVFIT_OFFSET_INFO_VERSION;
                assert_int_equal(mvfit_offsets_get(&info, o, i), 0);
                assert_true(info.frame_joint >= 0 && info.frame_joint < 24 && info.point);
                for (double v : info.offset) assert_true(std::isfinite(v));
              }
              mvfit_offsets_free(o);
              return 0;
            }},
            3000, 703);
}

void test_joint_maps(void**) {
  fuzz_text("joint maps", kJointMap, ".json",
            {[](const std::string& p) {
              mvfit_joint_map* m = nullptr;
              const int rc = mvfit_joint_map_load(&m, p.c_str());
              if (rc != 0) {
                assert_null(m);
                return rc;
              }
              size_t n = 0;
              const char* name = nullptr;
              assert_int_equal(mvfit_joint_map_num_entries(&n, m), 0);
              assert_true(n > 0);
              assert_int_equal(mvfit_joint_map_truth_name(&name, m, n - 1), 0);
              assert_non_null(name);
              mvfit_joint_map_free(m);
              return 0;
            }},
            3000, 704);
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {cmocka_unit_test(test_truth_json), cmocka_unit_test(test_truth_csv),
                              cmocka_unit_test(test_offsets), cmocka_unit_test(test_joint_maps)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
