// White-box tests of validate()/finalize() and of the model .npz reader/writer.
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "core/model/kinematics.hpp"
#include "core/model/model.hpp"
#include "io/npz/npz.hpp"
#include "npz/small_model.hpp"
#include "npz/npz_test_util.hpp"

using mvfit::Errc;
using mvfit::Model;

static std::string outp(const char* name) { return g_out + "/" + name; }

// Each mutation of a valid model must be caught with this code and message.
static void expect_invalid(const std::function<void(Model&)>& mutate, Errc code, const char* needle) {
  Model m = mvfit_test::small_model(30, 4);
  mvfit::validate(m);  // the unmutated model is valid
  mutate(m);
  expect_error([&] { mvfit::validate(m); }, code, needle);
}

static void test_validate_shapes(void**) {
  expect_invalid([](Model& m) { m.v_template.resize(0, 3); }, Errc::shape, "v_template");
  expect_invalid([](Model& m) { m.shapedirs.conservativeResize(89, 4); }, Errc::shape,
                 "shapedirs: expected 3N x B = 90 x B (N = 30), got 89 x 4");
  expect_invalid([](Model& m) { m.posedirs.conservativeResize(90, 206); }, Errc::shape,
                 "posedirs: expected 3N x 9(J-1) = 90 x 207 (N = 30, J = 24), or empty for none, got 90 x 206");
  expect_invalid([](Model& m) { m.j_regressor.conservativeResize(23, 30); }, Errc::shape,
                 "J_regressor: expected J x N = 24 x 30 (J = 24 parents), got 23 x 30");
  expect_invalid([](Model& m) { m.weights.conservativeResize(30, 25); }, Errc::shape,
                 "weights: expected N x J = 30 x 24 (J = 24 parents), got 30 x 25");
  expect_invalid([](Model& m) { m.parents.pop_back(); }, Errc::shape,
                 "J_regressor: expected J x N = 23 x 30 (J = 23 parents), got 24 x 30");
  expect_invalid([](Model& m) { m.landmark_vertices.pop_back(); }, Errc::shape, "landmark_names");
}

static void test_validate_nonfinite(void**) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_invalid([&](Model& m) { m.v_template(4, 2) = nan; }, Errc::nonfinite,
                 "v_template: non-finite value nan at row 4, column 2");
  expect_invalid([&](Model& m) { m.shapedirs(7, 1) = -inf; }, Errc::nonfinite, "shapedirs");
  expect_invalid([&](Model& m) { m.posedirs(0, 206) = inf; }, Errc::nonfinite, "posedirs");
  expect_invalid([&](Model& m) { m.j_regressor(23, 0) = nan; }, Errc::nonfinite, "J_regressor");
  expect_invalid([&](Model& m) { m.weights(3, 3) = nan; }, Errc::nonfinite, "weights");
}

static void test_validate_tree(void**) {
  expect_invalid([](Model& m) { m.parents[0] = 0; }, Errc::tree, "joint 0 must be the root");
  expect_invalid([](Model& m) { m.parents[9] = -1; }, Errc::tree, "joint 9 is a second root");
  expect_invalid([](Model& m) { m.parents[5] = 24; }, Errc::tree, "out-of-range parent 24");
  expect_invalid([](Model& m) { m.parents[5] = -3; }, Errc::tree, "out-of-range parent -3");
  expect_invalid([](Model& m) { m.parents[4] = 4; }, Errc::tree, "joint 4 is its own parent");
  // 1 -> 4 -> 7 -> 1 loops; joint 1 never reaches the root.
  expect_invalid([](Model& m) { m.parents[1] = 7; }, Errc::tree, "cycle");
  // A tree need not be ordered parent-before-child: joint 1 under joint 5 is valid.
  Model m = mvfit_test::small_model(30, 4);
  m.parents[1] = 5;
  mvfit::validate(m);
}

static void test_validate_weights_faces_landmarks(void**) {
  expect_invalid([](Model& m) { m.weights.row(11) *= 1.0011; }, Errc::weights,
                 "weights: row 11 sums to 1.0011");
  {
    Model m = mvfit_test::small_model(30, 4);
    m.weights.row(2) *= 1.0009;  // inside the 1e-3 tolerance
    mvfit::validate(m);
  }
  expect_invalid([](Model& m) { m.faces(3, 1) = 30; }, Errc::inval, "face 3 has vertex index 30");
  expect_invalid([](Model& m) { m.faces(0, 0) = -1; }, Errc::inval, "face 0");
  expect_invalid([](Model& m) { m.landmark_vertices[1] = 30; }, Errc::inval, "'left_heel'");
  expect_invalid([](Model& m) { m.landmark_names[2] = "nose"; }, Errc::inval, "more than once");
  expect_invalid([](Model& m) { m.landmark_names[0].clear(); }, Errc::inval, "empty");
}

static void test_finalize(void**) {
  Model m = mvfit_test::small_model(30, 4);
  m.parents[1] = 5;  // out of index order on purpose
  mvfit::validate(m);
  mvfit::finalize(m);
  for (int j = 0; j < 24; ++j)
    for (int c = 0; c < 3; ++c) {
      double jt = 0;
      for (int i = 0; i < 30; ++i) jt += m.j_regressor(j, i) * m.v_template(i, c);
      assert_true(std::abs(m.j_template(j, c) - jt) < 1e-12);
      for (int b = 0; b < 4; ++b) {
        double js = 0;
        for (int i = 0; i < 30; ++i) js += m.j_regressor(j, i) * m.shapedirs(3 * i + c, b);
        assert_true(std::abs(m.j_shapedirs(3 * j + c, b) - js) < 1e-12);
      }
    }
  assert_int_equal(m.j_shapedirs.rows(), 72);
  assert_int_equal(m.order.size(), 24);
  std::vector<int> pos(24, -1);
  for (int k = 0; k < 24; ++k) pos[m.order[k]] = k;
  for (int k = 0; k < 24; ++k) assert_true(pos[k] >= 0);
  for (int k = 1; k < 24; ++k) assert_true(pos[m.parents[k]] < pos[k]);
  const Model before = m;
  mvfit::finalize(m);  // idempotent
  assert_true(m.j_shapedirs == before.j_shapedirs && m.order == before.order);
  assert_int_equal(m.find_landmark("left_heel"), 1);
  assert_int_equal(m.find_landmark("chin"), -1);
  assert_string_equal(mvfit::joint_name(0), "pelvis");
  assert_string_equal(mvfit::joint_name(23), "right_hand");
  assert_null(mvfit::joint_name(24));
}

static void test_model_roundtrip(void**) {
  Model m = mvfit_test::small_model(50, 6, 11, 40);
  mvfit::validate(m);
  mvfit::finalize(m);
  const std::string p = outp("written_model.npz");  // also read by check_written.py
  mvfit::io::save_model_npz(m, p);
  const Model r = mvfit::io::load_model_npz(p);
  assert_true(r.v_template == m.v_template);
  assert_true(r.shapedirs == m.shapedirs);
  assert_true(r.posedirs == m.posedirs);
  assert_true(r.j_regressor == m.j_regressor);
  assert_true(r.weights == m.weights);
  assert_true(r.parents == m.parents);
  assert_true(r.faces == m.faces);
  assert_true(r.landmark_names == m.landmark_names);
  assert_true(r.landmark_vertices == m.landmark_vertices);
  assert_true(r.j_shapedirs == m.j_shapedirs);
  assert_string_equal(r.name.c_str(), "written_model");
  // Saving over an existing file replaces it whole and leaves no temporary.
  Model m2 = mvfit_test::small_model(20, 2, 5, 10);
  mvfit::io::save_model_npz(m2, p);
  assert_int_equal(mvfit::io::load_model_npz(p).num_vertices(), 20);
  mvfit::io::save_model_npz(m, p);
  // An invalid model is refused before anything is written.
  m2.weights(0, 0) += 0.5;
  expect_error([&] { mvfit::io::save_model_npz(m2, outp("never.npz")); }, Errc::weights, "row 0");
  assert_int_equal(access(outp("never.npz").c_str(), F_OK), -1);
}

// Rewrites a saved model's float arrays as float32: it must load, equal to
// float precision.
static void test_float32_model(void**) {
  Model m = mvfit_test::small_model(40, 3, 3, 30);
  mvfit::io::save_model_npz(m, outp("f64.npz"));
  auto arrays = mvfit::io::read_npz(outp("f64.npz"));
  for (const char* k : {"v_template", "shapedirs", "posedirs", "J_regressor"})
    arrays.at(k).dtype = "<f4";
  // float32 rows of weights still sum to 1 within 1e-3.
  arrays.at("weights").dtype = "<f4";
  arrays.at("f").dtype = "<u4";
  mvfit::io::write_npz(outp("f32.npz"), arrays);
  auto raw = mvfit::io::read_npz(outp("f32.npz"));
  assert_string_equal(raw.at("shapedirs").dtype.c_str(), "<f4");
  const Model r = mvfit::io::load_model_npz(outp("f32.npz"));
  assert_true((r.v_template - m.v_template).cwiseAbs().maxCoeff() < 1e-7);
  assert_true((r.shapedirs - m.shapedirs).cwiseAbs().maxCoeff() < 1e-7);
  assert_true((r.weights - m.weights).cwiseAbs().maxCoeff() < 1e-7);
  assert_true(r.faces == m.faces);
  assert_true(r.v_template != m.v_template);  // really went through float32
}

// A 6890-vertex file without landmark keys gets smplx's SMPL vertex ids; one
// with the keys keeps its own.
static void test_smpl_default_landmarks(void**) {
  Model m = mvfit_test::small_model(6890, 1, 9, 10);
  m.posedirs.setZero();
  m.landmark_names.clear();
  m.landmark_vertices.clear();
  mvfit::io::save_model_npz(m, outp("smpl_like.npz"));
  const Model r = mvfit::io::load_model_npz(outp("smpl_like.npz"));
  assert_int_equal(r.num_landmarks(), 11);
  assert_int_equal(r.landmark_vertices[r.find_landmark("nose")], 332);
  assert_int_equal(r.landmark_vertices[r.find_landmark("left_big_toe")], 3216);
  assert_int_equal(r.landmark_vertices[r.find_landmark("right_heel")], 6787);
  assert_int_equal(r.landmark_vertices[r.find_landmark("left_ear")], 583);
  m.landmark_names = {"head_top"};
  m.landmark_vertices = {411};
  mvfit::io::save_model_npz(m, outp("smpl_like.npz"));
  const Model r2 = mvfit::io::load_model_npz(outp("smpl_like.npz"));
  assert_int_equal(r2.num_landmarks(), 1);
  assert_int_equal(r2.find_landmark("nose"), -1);
  unlink(outp("smpl_like.npz").c_str());
  // Any other vertex count without landmark keys has none.
  Model s = mvfit_test::small_model(33, 2);
  s.landmark_names.clear();
  s.landmark_vertices.clear();
  mvfit::io::save_model_npz(s, outp("nolm.npz"));
  assert_int_equal(mvfit::io::load_model_npz(outp("nolm.npz")).num_landmarks(), 0);
}

// No pose correctives = an empty posedirs: valid, evaluated as zero, written as
// a float32 zero (N, 3, 207) array for SMPL tools, read back as empty; a file
// whose posedirs are all zero loads as empty too (no 3N x 207 matrix kept).
static void test_empty_posedirs(void**) {
  Model m = mvfit_test::small_model(30, 4);
  m.posedirs.setZero();
  Model e = m;
  e.posedirs.resize(0, 0);
  mvfit::validate(e);
  mvfit::finalize(e);
  mvfit::finalize(m);
  std::vector<double> pose(72), va(90), vb(90);
  for (int k = 0; k < 72; ++k) pose[k] = 0.4 * std::sin(0.9 * k);
  mvfit::forward(m, nullptr, 0, pose.data(), nullptr, va.data(), nullptr);
  mvfit::forward(e, nullptr, 0, pose.data(), nullptr, vb.data(), nullptr);
  assert_true(va == vb);
  mvfit::Kinematics ka(m, {0, 7, 29}, 4), kb(e, {0, 7, 29}, 4);
  mvfit::PoseEval pa = ka.make_eval(), pb = kb.make_eval();
  const std::vector<double> betas{0.5, -1, 0.2, 0.1}, trans{0.1, 0.2, 0.3};
  ka.evaluate(betas.data(), pose.data(), trans.data(), true, pa);
  kb.evaluate(betas.data(), pose.data(), trans.data(), true, pb);
  assert_true(pa.points == pb.points && pa.d_points_d_pose == pb.d_points_d_pose);
  mvfit::io::save_model_npz(e, outp("empty_pd.npz"));
  const auto raw = mvfit::io::read_npz(outp("empty_pd.npz"));
  assert_string_equal(raw.at("posedirs").dtype.c_str(), "<f4");
  assert_true(raw.at("posedirs").shape == (std::vector<int64_t>{30, 3, 207}));
  for (double x : raw.at("posedirs").data) assert_true(x == 0.0);
  assert_int_equal(mvfit::io::load_model_npz(outp("empty_pd.npz")).posedirs.size(), 0);
  mvfit::io::save_model_npz(m, outp("zero_pd.npz"));  // float64 zeros
  assert_int_equal(mvfit::io::load_model_npz(outp("zero_pd.npz")).posedirs.size(), 0);
  // A wrong-sized non-empty posedirs is still an error.
  e.posedirs.resize(0, 207);
  expect_error([&] { mvfit::validate(e); }, Errc::shape, "or empty for none");
}

// posedirs in smplx's flattened layouts (3N, 207) and (207, 3N) load the same.
static void test_posedirs_layouts(void**) {
  Model m = mvfit_test::small_model(25, 2, 4, 10);
  mvfit::io::save_model_npz(m, outp("pd.npz"));
  auto arrays = mvfit::io::read_npz(outp("pd.npz"));
  arrays.at("posedirs").shape = {75, 207};
  mvfit::io::write_npz(outp("pd_flat.npz"), arrays);
  assert_true(mvfit::io::load_model_npz(outp("pd_flat.npz")).posedirs == m.posedirs);
  mvfit::io::NpyArray& pd = arrays.at("posedirs");
  pd.shape = {207, 75};
  for (int r = 0; r < 75; ++r)
    for (int p = 0; p < 207; ++p) pd.data[size_t(p * 75 + r)] = m.posedirs(r, p);
  mvfit::io::write_npz(outp("pd_t.npz"), arrays);
  assert_true(mvfit::io::load_model_npz(outp("pd_t.npz")).posedirs == m.posedirs);
  pd.shape = {25, 3, 206};
  pd.data.resize(25 * 3 * 206);
  mvfit::io::write_npz(outp("pd_bad.npz"), arrays);
  expect_error([] { mvfit::io::load_model_npz(outp("pd_bad.npz")); }, Errc::shape,
               "key 'posedirs' must have shape (N, 3, 9(J-1)) = (25, 3, 207), got (25, 3, 206)");
}

// Corrupting any single byte of a model file gives either a model or an
// mvfit::Error - never a crash or another exception (scripts/test --sanitize runs
// it under ASan + UBSan; .ci/run does not, see the note in .ci/run).
static void test_corruption_never_crashes(void**) {
  Model m = mvfit_test::small_model(12, 2, 8, 6);
  mvfit::io::save_model_npz(m, outp("corrupt_src.npz"));
  std::ifstream in(outp("corrupt_src.npz"), std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937 rng(99);
  int errors = 0, loaded = 0;
  for (size_t pos = 0; pos < good.size(); pos += 1 + rng() % 37) {
    std::string bad = good;
    bad[pos] = char(bad[pos] ^ (1 + rng() % 255));
    std::ofstream(outp("corrupt.npz"), std::ios::binary) << bad;
    try {
      mvfit::io::load_model_npz(outp("corrupt.npz"));
      ++loaded;
    } catch (const mvfit::Error&) {
      ++errors;
    } catch (const std::exception& e) {
      fail_msg("byte %zu: unexpected exception %s", pos, e.what());
    }
  }
  printf("corrupted files: %d rejected with mvfit::Error, %d still loaded\n", errors, loaded);
  // The zip CRC covers every data byte, so nearly every corruption is caught;
  // what may still load are bytes no reader checks (timestamps, padding).
  assert_true(errors > 20 * loaded);
}

int npz_model_tests(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_validate_shapes),
      cmocka_unit_test(test_validate_nonfinite),
      cmocka_unit_test(test_validate_tree),
      cmocka_unit_test(test_validate_weights_faces_landmarks),
      cmocka_unit_test(test_finalize),
      cmocka_unit_test(test_model_roundtrip),
      cmocka_unit_test(test_float32_model),
      cmocka_unit_test(test_smpl_default_landmarks),
      cmocka_unit_test(test_posedirs_layouts),
      cmocka_unit_test(test_empty_posedirs),
      cmocka_unit_test(test_corruption_never_crashes),
  };
  return cmocka_run_group_tests_name("npz_model", tests, nullptr, nullptr);
}
