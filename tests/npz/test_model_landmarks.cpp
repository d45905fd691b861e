// Triangle landmarks: SMPL-X's face embedding (lmk_faces_idx, lmk_bary_coords,
// dynamic_lmk_*) as smplx reads it, mvfit's own landmark_triangles /
// landmark_bary, and a clear error for each malformed form.
#include <cmath>
#include <limits>
#include <map>

#include "core/model/model.hpp"
#include "io/npz/npz.hpp"
#include "npz/npz_test_util.hpp"
#include "npz/small_model.hpp"

using mvfit::Errc;
using mvfit::Model;
using mvfit::io::NpyArray;
using Arrays = std::map<std::string, NpyArray>;

namespace {

std::string outp(const char* name) { return g_out + "/" + name; }

NpyArray array(std::vector<int64_t> shape, std::vector<double> data, const char* dtype) {
  NpyArray a;
  a.shape = std::move(shape);
  a.dtype = dtype;
  a.data = std::move(data);
  return a;
}

// A small model's arrays plus SMPL-X's embedding: 51 static landmarks on faces
// 3k mod F, weights (1 + k mod 3, 2, 3) / sum; a 3-row dynamic table whose row 0
// uses faces 5k mod F.
Arrays smplx_arrays(const Model& m) {
  mvfit::io::save_model_npz(m, outp("lmk_src.npz"));
  Arrays a = mvfit::io::read_npz(outp("lmk_src.npz"));
  const int nf = m.num_faces();
  std::vector<double> fi, fb, di, db;
  for (int k = 0; k < 51; ++k) {
    fi.push_back((3 * k) % nf);
    const double w0 = 1 + k % 3, s = w0 + 5;
    fb.insert(fb.end(), {w0 / s, 2 / s, 3 / s});
  }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 17; ++k) {
      di.push_back(r == 0 ? (5 * k) % nf : (k + r) % nf);
      db.insert(db.end(), {0.5, 0.25, 0.25});
    }
  a["lmk_faces_idx"] = array({51}, fi, "<i8");
  a["lmk_bary_coords"] = array({51, 3}, fb, "<f8");
  a["dynamic_lmk_faces_idx"] = array({3, 17}, di, "<i8");
  a["dynamic_lmk_bary_coords"] = array({3, 17, 3}, db, "<f8");
  return a;
}

Model load(const Arrays& a, const char* name) {
  mvfit::io::write_npz(outp(name), a);
  return mvfit::io::load_model_npz(outp(name));
}

void expect_load_error(Arrays a, Errc code, const char* needle) {
  mvfit::io::write_npz(outp("lmk_bad.npz"), a);
  expect_error([&] { mvfit::io::load_model_npz(outp("lmk_bad.npz")); }, code, needle);
}

void test_smplx_embedding(void**) {
  const Model m = mvfit_test::small_model(40, 3, 5, 30);
  const Model r = load(smplx_arrays(m), "lmk_smplx.npz");
  // The file's 3 vertex landmarks, then the contour (face_0..16), then face_17..67.
  assert_int_equal(r.num_landmarks(), 3 + 68);
  assert_int_equal(int(r.landmark_tri.size()), 3 + 68);
  assert_int_equal(r.landmark_vertices[0], m.landmark_vertices[0]);  // nose: still its vertex
  assert_true(r.landmark_bary[0] == (std::array<double, 3>{1, 0, 0}));
  for (int k = 0; k < 68; ++k) {
    const int li = r.find_landmark("face_" + std::to_string(k));
    assert_true(li >= 3);
    const int face = k < 17 ? (5 * k) % 30 : (3 * (k - 17)) % 30;
    for (int c = 0; c < 3; ++c) assert_int_equal(r.landmark_tri[size_t(li)][size_t(c)], m.faces(face, c));
    const auto& w = r.landmark_bary[size_t(li)];
    assert_true(std::fabs(w[0] + w[1] + w[2] - 1.0) < 1e-15);
    // The vertex that stands for it (mvfit_model_landmark_vertex) is the heaviest
    // (the first of equals: weights 3, 2, 3 give vertex 0).
    int heaviest = 0;
    for (int c = 1; c < 3; ++c)
      if (w[size_t(c)] > w[size_t(heaviest)]) heaviest = c;
    assert_int_equal(r.landmark_vertices[size_t(li)], m.faces(face, heaviest));
  }
  // mvfit's own form keeps every triangle through a save and a load.
  mvfit::io::save_model_npz(r, outp("lmk_own.npz"));
  const Arrays own = mvfit::io::read_npz(outp("lmk_own.npz"));
  assert_true(own.count("landmark_triangles") && own.count("landmark_bary"));
  const Model back = mvfit::io::load_model_npz(outp("lmk_own.npz"));
  assert_true(back.landmark_names == r.landmark_names);
  assert_true(back.landmark_vertices == r.landmark_vertices);
  assert_true(back.landmark_tri == r.landmark_tri);
  assert_true(back.landmark_bary == r.landmark_bary);
  // A model of vertex landmarks only writes no triangle keys.
  mvfit::io::save_model_npz(m, outp("lmk_plain.npz"));
  assert_false(mvfit::io::read_npz(outp("lmk_plain.npz")).count("landmark_triangles"));
}

void test_smplx_embedding_variants(void**) {
  const Model m = mvfit_test::small_model(40, 3, 5, 30);
  // Without the dynamic table: the 51 static points only.
  Arrays a = smplx_arrays(m);
  a.erase("dynamic_lmk_faces_idx");
  a.erase("dynamic_lmk_bary_coords");
  const Model s = load(a, "lmk_static.npz");
  assert_int_equal(s.num_landmarks(), 3 + 51);
  assert_int_equal(s.find_landmark("face_0"), -1);
  assert_true(s.find_landmark("face_67") >= 0);
  // lmk_faces_idx alone only marks an SMPL-X file: no landmarks added.
  a.erase("lmk_bary_coords");
  assert_int_equal(load(a, "lmk_marker.npz").num_landmarks(), 3);
  // A name the file already has keeps the file's vertex.
  Arrays b = smplx_arrays(m);
  NpyArray& names = b["landmark_names"];
  names.strings[1] = "face_30";
  const Model kept = load(b, "lmk_kept.npz");
  assert_int_equal(kept.num_landmarks(), 3 + 67);
  assert_int_equal(kept.landmark_vertices[size_t(kept.find_landmark("face_30"))], m.landmark_vertices[1]);
}

void test_malformed_embeddings(void**) {
  const Model m = mvfit_test::small_model(40, 3, 5, 30);
  const Arrays good = smplx_arrays(m);
  Arrays a = good;
  a["lmk_faces_idx"].data[7] = 30;  // F = 30
  expect_load_error(a, Errc::inval, "'lmk_faces_idx' has face 30 at index 7, outside 0..29");
  a = good;
  a["lmk_faces_idx"].data[2] = -1;
  expect_load_error(a, Errc::inval, "lmk_faces_idx");
  a = good;
  a["lmk_faces_idx"] = array({50}, std::vector<double>(50, 0.0), "<i8");
  expect_load_error(a, Errc::shape, "'lmk_faces_idx' has shape (50,)");
  a = good;
  a["lmk_bary_coords"] = array({51, 2}, std::vector<double>(102, 0.5), "<f8");
  expect_load_error(a, Errc::shape, "'lmk_bary_coords' has shape (51, 2)");
  a = good;
  a["lmk_bary_coords"].data[3] = 0.9;  // row 1 now sums to more than 1
  expect_load_error(a, Errc::inval, "barycentric weights sum to");
  a = good;
  a["lmk_bary_coords"].data[4] = std::numeric_limits<double>::quiet_NaN();
  expect_load_error(a, Errc::nonfinite, "barycentric weight is not finite");
  a = good;
  a.erase("lmk_faces_idx");
  expect_load_error(a, Errc::missing, "'lmk_faces_idx' is missing");
  a = good;
  a.erase("dynamic_lmk_bary_coords");
  expect_load_error(a, Errc::missing, "'dynamic_lmk_bary_coords' is missing");
  a = good;
  a["dynamic_lmk_faces_idx"] = array({3, 16}, std::vector<double>(48, 0.0), "<i8");
  expect_load_error(a, Errc::shape, "dynamic_lmk_faces_idx");
  a = good;
  a["dynamic_lmk_faces_idx"].data[4] = 99;
  expect_load_error(a, Errc::inval, "'dynamic_lmk_faces_idx' has face 99");
  // mvfit's own keys go together and need one row per landmark.
  mvfit::io::save_model_npz(load(good, "lmk_ok.npz"), outp("lmk_own2.npz"));
  const Arrays own = mvfit::io::read_npz(outp("lmk_own2.npz"));
  a = own;
  a.erase("landmark_bary");
  expect_load_error(a, Errc::missing, "'landmark_bary' is missing");
  a = own;
  a["landmark_triangles"].shape = {70, 3};
  a["landmark_triangles"].data.resize(210);
  expect_load_error(a, Errc::shape, "'landmark_triangles' has shape (70, 3)");
  a = own;
  a["landmark_triangles"].data[5] = 40;  // N = 40
  expect_load_error(a, Errc::inval, "'landmark_triangles' has vertex 40");
}

}  // namespace

int npz_landmark_tests(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_smplx_embedding),
      cmocka_unit_test(test_smplx_embedding_variants),
      cmocka_unit_test(test_malformed_embeddings),
  };
  return cmocka_run_group_tests_name("npz_landmarks", tests, nullptr, nullptr);
}
