// `mvfit model convert IN.pkl --out OUT.npz`: the .npz it writes is read back
// (C API) to the pickle's model - same counts, tree, faces and posed vertices
// and joints to 1e-12 - for SMPL- and SMPL-X-shaped pickles (make_pickles.py of
// tests/pkl); the output takes --out (or the old positional form, with a note)
// and --force like every single-file output; bad input is a clear message in
// the user's words and writes nothing. argv: the tool, the pickles' folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include <mvfit/mvfit.h>

#include "cli/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

std::string g_bin, g_pkl, g_tmp;
using mvfit::testing::contains;
using mvfit::testing::Run;

Run run(const std::string& args) { return mvfit::testing::run_tool(g_bin, args); }

void expect(const Run& r, int rc, const std::string& needle) {
  mvfit::testing::expect_run(r, rc, needle);
  assert_false(contains(r.out, "mvfit_") || contains(r.out, "MVFIT_"));  // the user's words
}

std::string pkl(const std::string& name) { return "'" + g_pkl + "/" + name + "'"; }

mvfit_model* load(const std::string& path) {
  mvfit_model* m = nullptr;
  if (mvfit_model_load(&m, path.c_str()) != MVFIT_OK) fail_msg("%s: %s", path.c_str(), mvfit_error_last()->message);
  return m;
}

// The converted .npz against the pickle: counts, parents, faces, forward.
void expect_identical(const std::string& pkl_path, const std::string& npz_path) {
  mvfit_model* a = load(pkl_path);
  mvfit_model* b = load(npz_path);
  const int nv = mvfit_model_num_vertices(a), nj = mvfit_model_num_joints(a), nb = mvfit_model_num_betas(a);
  assert_int_equal(nv, mvfit_model_num_vertices(b));
  assert_int_equal(nj, mvfit_model_num_joints(b));
  assert_int_equal(nb, mvfit_model_num_betas(b));
  assert_int_equal(mvfit_model_num_landmarks(a), mvfit_model_num_landmarks(b));
  std::vector<int32_t> pa(static_cast<size_t>(nj)), pb(pa);
  size_t n = 0;
  assert_int_equal(mvfit_model_joint_parents(pa.data(), pa.size(), &n, a), MVFIT_OK);
  assert_int_equal(mvfit_model_joint_parents(pb.data(), pb.size(), &n, b), MVFIT_OK);
  assert_true(pa == pb);
  size_t nf = 0;
  assert_int_equal(mvfit_model_faces(a, nullptr, 0, &nf), MVFIT_OK);
  std::vector<int32_t> fa(3 * nf), fb(3 * nf);
  assert_int_equal(mvfit_model_faces(a, fa.data(), fa.size(), &nf), MVFIT_OK);
  assert_int_equal(mvfit_model_faces(b, fb.data(), fb.size(), &nf), MVFIT_OK);
  assert_true(fa == fb);
  std::vector<double> pose(3 * static_cast<size_t>(nj)), betas(static_cast<size_t>(nb));
  std::vector<double> va(3 * static_cast<size_t>(nv)), vb(va), ja(pose), jb(pose);
  for (size_t i = 0; i < pose.size(); ++i) pose[i] = 0.3 * std::sin(1.7 * double(i));
  for (size_t i = 0; i < betas.size(); ++i) betas[i] = 1.5 * std::cos(0.9 * double(i));
  assert_int_equal(mvfit_model_forward(a, betas.data(), betas.size(), pose.data(), nullptr, va.data(), va.size(),
                                       ja.data(), ja.size()), MVFIT_OK);
  assert_int_equal(mvfit_model_forward(b, betas.data(), betas.size(), pose.data(), nullptr, vb.data(), vb.size(),
                                       jb.data(), jb.size()), MVFIT_OK);
  double worst = 0;
  for (size_t i = 0; i < va.size(); ++i) worst = std::fmax(worst, std::fabs(va[i] - vb[i]));
  for (size_t i = 0; i < ja.size(); ++i) worst = std::fmax(worst, std::fabs(ja[i] - jb[i]));
  std::printf("%s -> %s: posed vertices and joints within %.1e m\n", pkl_path.c_str(), npz_path.c_str(), worst);
  assert_true(worst <= 1e-12);  // float64 written, float64 read: 0
  mvfit_model_free(a);
  mvfit_model_free(b);
}

void test_convert(void**) {
  const std::string out = g_tmp + "/smpl.npz";
  expect(run("model convert " + pkl("smpl.pkl") + " --out '" + out + "'"), 0,
         "300 vertices, 24 joints, 10 shape directions");
  expect_identical(g_pkl + "/smpl.pkl", out);
  const std::string x = g_tmp + "/smplx.npz";
  expect(run("model convert " + pkl("smplx.pkl") + " --out '" + x + "'"), 0, "55 joints, 300 shape directions");
  expect_identical(g_pkl + "/smplx.pkl", x);
  // `mvfit model info` reads the converted file.
  expect(run("model info --model '" + x + "'"), 0, "joints:     55");
}

void test_output_conventions(void**) {
  const std::string out = g_tmp + "/h.npz";
  Run r = run("model convert " + pkl("smplh.pkl") + " '" + out + "'");  // the positional form
  expect(r, 0, "wrote");
  assert_true(contains(r.out, "deprecated: write --out"));
  expect(run("model convert " + pkl("smplh.pkl") + " --out '" + out + "'"), 4, "exists (use --force to replace it)");
  expect(run("model convert " + pkl("smplh.pkl") + " --out '" + out + "' --force"), 0, "52 joints");
  expect(run("model convert " + pkl("smplh.pkl") + " --out '" + g_tmp + "/h.obj'"), 2, "writes an .npz");
  expect(run("model convert " + pkl("smplh.pkl")), 2, "--out FILE is required");
  expect(run("model convert --out '" + g_tmp + "/x.npz'"), 2, "IN");
  expect(run("help model convert"), 0, "Usage: mvfit model convert");
}

void test_bad_input(void**) {
  const std::string out = g_tmp + "/bad.npz";
  expect(run("model convert '" + g_tmp + "/none.pkl' --out '" + out + "'"), 3, "no such file");
  expect(run("model convert " + pkl("os_system.pkl") + " --out '" + out + "'"), 3,
         "global 'posix.system' is refused");
  expect(run("model convert " + pkl("unknown_opcode.pkl") + " --out '" + out + "'"), 3, "unknown opcode");
  expect(run("model convert " + pkl("shape_vt.pkl") + " --out '" + out + "'"), 3, "'v_template' must have shape");
  expect(run("model convert " + pkl("huge_length.pkl") + " --out '" + out + "'"), 3, "the file has 3 left");
  assert_false(fs::exists(out));  // nothing written
  assert_false(fs::exists(g_pkl + "/PWNED"));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MVFIT_BIN PICKLES_DIR\n", argv[0]);
    return 2;
  }
  g_bin = argv[1];
  g_pkl = argv[2];
  g_tmp = mvfit::testing::make_temp_dir("pkl-convert-");
  if (g_tmp.empty()) return 1;
  const CMUnitTest tests[] = {
      cmocka_unit_test(test_convert),
      cmocka_unit_test(test_output_conventions),
      cmocka_unit_test(test_bad_input),
  };
  const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
  mvfit::testing::remove_temp_dir(g_tmp);
  return rc;
}
