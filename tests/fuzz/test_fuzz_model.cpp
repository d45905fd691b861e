// Mutation fuzzing of the model-bound readers through the C API (fuzz.hpp):
// mvfit_model_load on .npz files (damage inside the .npy members - headers,
// shapes, dtypes - repacked into a valid zip; damage to the zip itself, stored
// and deflated; truncation every 11 bytes), mvfit_marker_set_load (JSON) for
// the tiny model, mvfit_fitter_load_pose_prior (.npz), and mvfit_model_load on
// mutated pickles (tests/pkl's fixture; argv[1] is its folder). Seeds are written
// here: a 6-vertex SMPL-format model, a 3-marker set, a 2-component prior.
#include <cmath>
#include <cstdio>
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

using fuzz::Members;

const int kN = 6, kJ = 24;

Members model_members() {
  std::vector<double> vt, sd, pd, jr(kJ * kN, 1.0 / kN), w(kN * kJ, 1.0 / kJ);
  for (int i = 0; i < kN * 3; ++i) vt.push_back(0.1 * ((i * 7) % 11) - 0.5);
  for (int i = 0; i < kN * 3 * 2; ++i) sd.push_back(0.01 * ((i * 5) % 7));
  for (int i = 0; i < kN * 3 * 207; ++i) pd.push_back(0.001 * ((i * 3) % 5));
  std::vector<int64_t> kt = {4294967295, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  for (int j = 0; j < kJ; ++j) kt.push_back(j);
  return {{"v_template.npy", fuzz::npy_f8({kN, 3}, vt)},
          {"shapedirs.npy", fuzz::npy_f8({kN, 3, 2}, sd)},
          {"posedirs.npy", fuzz::npy_f4({kN, 3, 207}, pd)},
          {"J_regressor.npy", fuzz::npy_f8({kJ, kN}, jr)},
          {"weights.npy", fuzz::npy_f8({kN, kJ}, w)},
          {"kintree_table.npy", fuzz::npy_u4({2, kJ}, kt)},
          {"f.npy", fuzz::npy_i8({4, 3}, {0, 1, 2, 2, 3, 4, 4, 5, 0, 1, 3, 5})},
          {"landmark_names.npy", fuzz::npy_str({"nose", "left_heel"})},
          {"landmark_vertices.npy", fuzz::npy_i8({2}, {0, 5})}};
}

// A loaded model must answer queries and evaluate to finite joints.
int use_model(mvfit_model* m) {
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(m, &info), 0);
  assert_true(info.num_vertices > 0 && info.num_joints > 0);
  std::vector<double> joints(size_t(3 * info.num_joints)), pose(joints.size(), 0.1);
  assert_int_equal(mvfit_model_forward(m, nullptr, 0, pose.data(), nullptr, nullptr, 0,
                                       joints.data(), joints.size()), 0);
  for (double v : joints) assert_true(std::isfinite(v));
  for (int l = 0; l < info.num_landmarks; ++l) {
    const char* name = nullptr;
    assert_int_equal(mvfit_model_landmark_name(m, l, &name), 0);
    assert_non_null(name);
  }
  mvfit_model_free(m);
  return 0;
}

int load_model(const std::string& path) {
  mvfit_model* m = nullptr;
  const int rc = mvfit_model_load(&m, path.c_str());
  if (rc != 0) {
    assert_null(m);
    return rc;
  }
  return use_model(m);
}

// Damage inside one .npy member at a time (a well-formed header changed, or
// mutations, to the header 3 times in 4), zipped
// correctly, so the npy parser and the model checks see it.
void test_npy_members(void**) {
  const Members base = model_members();
  fuzz::Mutator mutate(101, true);
  fuzz::Tally tally("model npy members");
  const std::string path = fuzz::scratch() + "/m.npz";
  run_case(tally, path, fuzz::zip(base, false), load_model);
  assert_int_equal(tally.count(0), 1);  // the seed loads
  for (int r = 0; r < 2500; ++r) {
    Members m = base;
    auto& member = m[mutate.rng()() % m.size()].second;
    const size_t header = 10 + size_t(uint8_t(member[8])) + 256 * size_t(uint8_t(member[9]));
    member = r % 2 ? fuzz::npy_reshape(member, mutate.rng()) : mutate(member, {{0, header}});
    run_case(tally, path, fuzz::zip(m, r % 4 == 0), load_model);
  }
  tally.print();
  assert_true(tally.count(MVFIT_EFORMAT) > 100 && tally.count(MVFIT_ESHAPE) > 100);
}

// Damage to the zip (headers 3 times in 4), stored and deflated, and every 11th truncation.
void test_zip(void**) {
  fuzz::Tally tally("model zip");
  const std::string path = fuzz::scratch() + "/z.npz";
  for (bool deflate : {false, true}) {
    const std::string z = fuzz::zip(model_members(), deflate);
    fuzz::Mutator mutate(deflate ? 202 : 203, false);
    const auto hot = fuzz::zip_hot(z);
    for (int r = 0; r < 1500; ++r) run_case(tally, path, mutate(z, hot), load_model);
    for (const auto& t : fuzz::truncations(z, deflate ? 5 : 11)) run_case(tally, path, t, load_model);
  }
  tally.print();
  assert_true(tally.count(MVFIT_EFORMAT) + tally.count(MVFIT_ETRUNCATED) > 1000);
}

// Regression (found by test_zip): a central directory claiming ~4 GB for a
// 144-byte member made read_member allocate and zero the claimed size (100 s,
// 4 GB); now memory follows the data and the member is reported truncated.
void test_huge_recorded_size(void**) {
  fuzz::Tally tally("model zip size regression");
  const std::string path = fuzz::scratch() + "/huge.npz";
  for (bool deflate : {false, true}) {
    std::string z = fuzz::zip(model_members(), deflate);
    const size_t central = z.rfind("PK\x01\x02");  // the last member's entry
    for (int k = 0; k < 4; ++k) z[central + 24 + size_t(k)] = "\x7f\xff\xff\xff"[k];
    run_case(tally, path, z, load_model);
  }
  tally.print();
  assert_int_equal(tally.count(MVFIT_ETRUNCATED) + tally.count(MVFIT_EFORMAT), 2);
  assert_true(tally.slowest_s < 1.0);
}

mvfit_model* tiny_model() {
  const std::string path = fuzz::scratch() + "/tiny.npz";
  fuzz::spit(path, fuzz::zip(model_members(), false));
  mvfit_model* m = nullptr;
  assert_int_equal(mvfit_model_load(&m, path.c_str()), 0);
  return m;
}

void test_marker_sets(void**) {
  const std::string seed =
      "{\"format\": \"mvfit-markers-1\", \"num_vertices\": 6,\n"
      " \"markers\": [{\"name\": \"RASI\", \"vertex\": 4},\n"
      "  {\"name\": \"C7\", \"vertices\": [1, 2, 3], \"weights\": [0.2, 0.3, 0.5], \"offset\": 0.012},\n"
      "  {\"name\": \"LASI\", \"vertices\": [0, 5]}]}\n";
  mvfit_model* model = tiny_model();
  fuzz::Tally tally("marker sets");
  const std::string path = fuzz::scratch() + "/markers.json";
  auto load = [&](const std::string& p) {
    mvfit_marker_set* set = nullptr;
    const int rc = mvfit_marker_set_load(&set, p.c_str(), model);
    if (rc != 0) {
      assert_null(set);
      return rc;
    }
    size_t n = 0;
    const char* name = nullptr;
    assert_int_equal(mvfit_marker_set_count(&n, set), 0);
    assert_true(n > 0);
    for (size_t i = 0; i < n; ++i) {  // names are non-empty C strings
      assert_int_equal(mvfit_marker_set_name(&name, set, i), 0);
      assert_true(name && name[0]);
    }
    mvfit_marker_set_free(set);
    return 0;
  };
  run_case(tally, path, seed, load);
  assert_int_equal(tally.count(0), 1);
  fuzz::Mutator mutate(303, true);
  for (int r = 0; r < 3000; ++r) run_case(tally, path, mutate(seed), load);
  for (const auto& t : fuzz::truncations(seed, 1)) run_case(tally, path, t, load);
  // Regression (found here): a marker name holding a NUL ("\u0000") loaded and
  // was handed out cut short (empty here).
  std::string nul = seed;
  nul.replace(nul.find("RASI"), 4, "\\u0000RASI");
  fuzz::Tally regression("marker name regression");
  run_case(regression, path, nul, load);
  assert_int_equal(regression.count(MVFIT_EINVAL), 1);
  // Regression (found by a stand-alone probe of 100 000 nested arrays in each
  // JSON reader): the reader quoted a wrong "format" with dump(), which recursed
  // once per level and overflowed the stack (AddressSanitizer: stack-overflow).
  std::string deep = seed;
  deep.replace(deep.find("\"mvfit-markers-1\""), 17, std::string(100000, '[') + std::string(100000, ']'));
  run_case(regression, path, deep, load);
  assert_int_equal(regression.count(MVFIT_EFORMAT), 1);
  tally.print();
  assert_true(tally.count(MVFIT_EFORMAT) > 100 && tally.count(0) > 10);
  mvfit_model_free(model);
}

void test_pose_prior(void**) {
  const int d = 69, k = 2;
  std::vector<double> means(k * d), covars(size_t(k) * d * d, 0.0);
  for (int i = 0; i < k * d; ++i) means[size_t(i)] = 0.01 * (i % 13) - 0.05;
  for (int c = 0; c < k; ++c)
    for (int i = 0; i < d; ++i) covars[size_t(c) * d * d + size_t(i) * d + size_t(i)] = 0.1 + 0.01 * c;
  const Members base = {{"means.npy", fuzz::npy_f8({k, d}, means)},
                        {"covars.npy", fuzz::npy_f4({k, d, d}, covars)},
                        {"weights.npy", fuzz::npy_f8({k}, {0.6, 0.4})}};
  mvfit_model* model = tiny_model();
  mvfit_fitter* fitter = nullptr;
  assert_int_equal(mvfit_fitter_new(&fitter, model, nullptr), 0);
  fuzz::Tally tally("pose priors");
  const std::string path = fuzz::scratch() + "/prior.npz";
  auto load = [&](const std::string& p) {
    const int rc = mvfit_fitter_load_pose_prior(fitter, p.c_str());
    size_t n = 0;
    assert_int_equal(mvfit_fitter_num_keypoints(&n, fitter), 0);  // the fitter stays usable
    assert_int_equal(n, kJ);
    return rc;
  };
  run_case(tally, path, fuzz::zip(base, false), load);
  assert_int_equal(tally.count(0), 1);
  fuzz::Mutator text(404, true), bytes(405, false);
  for (int r = 0; r < 1500; ++r) {
    Members m = base;
    auto& member = m[r % m.size()].second;
    member = r % 2 ? fuzz::npy_reshape(member, text.rng()) : text(member, {{0, 128}});
    run_case(tally, path, fuzz::zip(m, r % 3 == 0), load);
  }
  const std::string z = fuzz::zip(base, true);
  for (int r = 0; r < 500; ++r) run_case(tally, path, bytes(z, fuzz::zip_hot(z)), load);
  for (const auto& t : fuzz::truncations(z, 7)) run_case(tally, path, t, load);
  tally.print();
  assert_true(tally.count(MVFIT_EFORMAT) > 100 && tally.count(MVFIT_ESHAPE) > 10);
  mvfit_fitter_free(fitter);
  mvfit_model_free(model);
}

// The pickle reader has its own white-box fuzz suite (tests/pkl); this is the
// same kind of damage through mvfit_model_load, so the C boundary sees it too.
std::string g_pickles;  // argv[1]: the folder tests/pkl's fixture wrote

void test_pickles(void**) {
  fuzz::Tally tally("model pickles");
  const std::string path = fuzz::scratch() + "/m.pkl";
  for (const char* file : {"tiny.pkl", "tiny_p4.pkl"}) {
    const std::string base = fuzz::slurp(g_pickles + "/" + file);
    run_case(tally, path, base, load_model);
    fuzz::Mutator mutate(file[5] == 'p' ? 801 : 802, false);
    for (int r = 0; r < 1000; ++r) run_case(tally, path, mutate(base), load_model);
    for (const auto& t : fuzz::truncations(base, 3)) run_case(tally, path, t, load_model);
  }
  tally.print();
  assert_true(tally.count(0) > 2 && tally.count(MVFIT_EFORMAT) > 100 && tally.count(MVFIT_ETRUNCATED) > 100);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PICKLE_FIXTURE_DIR\n", argv[0]);
    return 2;
  }
  g_pickles = argv[1];
  const CMUnitTest tests[] = {cmocka_unit_test(test_npy_members), cmocka_unit_test(test_zip),
                              cmocka_unit_test(test_huge_recorded_size),
                              cmocka_unit_test(test_marker_sets), cmocka_unit_test(test_pose_prior),
                              cmocka_unit_test(test_pickles)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
