// mvfit_glb_writer (mvfit/export.h): a take's .glb written in batches must be
// byte for byte the file mvfit_glb_write_model writes in one call (whose
// content test_export.cpp re-skins and the glTF validator checks), whatever the
// batches and the take's length; and a writer that fails or is freed
// unfinished leaves nothing in the folder, neither the .glb nor its spool.
#include <mvfit/mvfit.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "temp_dir.hpp"

// cmocka last: it defines a fail() macro that clashes with iostreams.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

std::string tmpdir;

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Every name in a folder (hidden ones too), "." and ".." aside.
std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") out.push_back(n);
  }
  closedir(d);
  return out;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = tmpdir + "/" + name;
  assert_int_equal(mkdir(d.c_str(), 0755), 0);
  return d;
}

// A take with every joint moving, the root turning through more than a full
// turn (so quaternions change hemisphere and are flipped back) and wandering.
void make_take(size_t F, std::vector<double>& poses, std::vector<double>& trans) {
  poses.assign(72 * F, 0.0);
  trans.assign(3 * F, 0.0);
  for (size_t f = 0; f < F; ++f) {
    for (int k = 0; k < 72; ++k) poses[72 * f + k] = 0.6 * std::sin(0.05 * f + 1.7 * k);
    poses[72 * f + 1] = 0.01 * f;  // the root about y, unbounded
    trans[3 * f] = 0.3 * std::sin(0.01 * f);
    trans[3 * f + 1] = 0.9 + 0.05 * std::cos(0.03 * f);
    trans[3 * f + 2] = 0.001 * f;
  }
}

// Writes frames [0, F) through a writer in batches of `batch` and compares with
// the one-shot file.
void check_same(mvfit_model* model, size_t F, size_t batch, bool z_up, const std::string& name) {
  const double betas[3] = {0.8, -1.1, 0.4};
  std::vector<double> poses, trans;
  make_take(F, poses, trans);
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.fps = 60;
  o.z_up = z_up ? 1 : 0;
  const std::string one = tmpdir + "/" + name + "_oneshot.glb", streamed = tmpdir + "/" + name + "_streamed.glb";
  assert_int_equal(mvfit_glb_write_model(one.c_str(), model, betas, 3, poses.data(), trans.data(),
                                         static_cast<uint32_t>(F), &o), 0);
  mvfit_glb_writer* w = nullptr;
  assert_int_equal(mvfit_glb_writer_new(&w, streamed.c_str(), model, &o), 0);
  for (size_t f = 0; f < F; f += batch) {
    const size_t n = std::min(batch, F - f);
    assert_int_equal(mvfit_glb_writer_add(w, &poses[72 * f], &trans[3 * f], n), 0);
  }
  assert_int_equal(mvfit_glb_writer_finish(w, betas, 3), 0);
  mvfit_glb_writer_free(w);
  const std::string a = slurp(one), b = slurp(streamed);
  assert_true(a.size() > 1000);
  assert_int_equal(a.size(), b.size());
  assert_true(a == b);
}

void test_same_bytes(void**) {
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  check_same(model, 1, 1, false, "one_frame");
  check_same(model, 5, 2, true, "short_zup");
  // The writer copies its spool in blocks of 661 frames (24 joints): 1500
  // frames cross two block boundaries, in batches that do not line up with them.
  check_same(model, 1500, 64, false, "long");
  check_same(model, 1500, 1500, true, "long_zup_one_batch");
  mvfit_model_free(model);
}

// A rejected batch adds nothing: the file is that of the good frames only.
void test_rejected_batch(void**) {
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  std::vector<double> poses, trans;
  make_take(4, poses, trans);
  const std::string one = tmpdir + "/rej_oneshot.glb", streamed = tmpdir + "/rej_streamed.glb";
  assert_int_equal(mvfit_glb_write_model(one.c_str(), model, nullptr, 0, poses.data(), trans.data(), 2, nullptr), 0);
  mvfit_glb_writer* w = nullptr;
  assert_int_equal(mvfit_glb_writer_new(&w, streamed.c_str(), model, nullptr), 0);
  assert_int_equal(mvfit_glb_writer_add(w, poses.data(), trans.data(), 1), 0);
  std::vector<double> bad(poses.begin() + 72, poses.end());
  bad[72 + 5] = NAN;  // the second frame of the batch: the first must not go in either
  assert_int_equal(mvfit_glb_writer_add(w, bad.data(), &trans[3], 2), MVFIT_ENONFINITE);
  assert_int_equal(mvfit_glb_writer_add(w, &poses[72], &trans[3], 1), 0);
  assert_int_equal(mvfit_glb_writer_finish(w, nullptr, 0), 0);
  mvfit_glb_writer_free(w);
  assert_true(slurp(one) == slurp(streamed));
  mvfit_model_free(model);
}

// Failures leave nothing behind: not the .glb, not a temporary file, not the spool.
void test_nothing_left(void**) {
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  std::vector<double> poses, trans;
  make_take(10, poses, trans);

  // Freed unfinished, with frames spooled.
  std::string d = fresh_dir("freed");
  mvfit_glb_writer* w = nullptr;
  assert_int_equal(mvfit_glb_writer_new(&w, (d + "/take.glb").c_str(), model, nullptr), 0);
  assert_int_equal(mvfit_glb_writer_add(w, poses.data(), trans.data(), 10), 0);
  assert_true(entries(d).empty());  // the spool is unlinked from the start
  mvfit_glb_writer_free(w);
  assert_true(entries(d).empty());

  // The folder gone before finish: EIO, and nothing appears.
  d = fresh_dir("gone");
  assert_int_equal(mvfit_glb_writer_new(&w, (d + "/take.glb").c_str(), model, nullptr), 0);
  assert_int_equal(mvfit_glb_writer_add(w, poses.data(), trans.data(), 10), 0);
  assert_int_equal(rmdir(d.c_str()), 0);
  assert_int_equal(mvfit_glb_writer_finish(w, nullptr, 0), MVFIT_EIO);
  assert_non_null(strstr(mvfit_error_last()->message, "take.glb"));
  assert_int_equal(mvfit_glb_writer_finish(w, nullptr, 0), MVFIT_EIO);  // spent
  mvfit_glb_writer_free(w);
  struct stat st;
  assert_int_not_equal(stat(d.c_str(), &st), 0);

  // The target cannot be replaced (a non-empty folder of that name): EIO, the
  // folder holds only what it held.
  d = fresh_dir("blocked");
  const std::string target = d + "/take.glb";
  assert_int_equal(mkdir(target.c_str(), 0755), 0);
  std::ofstream(target + "/keep") << "x";
  assert_int_equal(mvfit_glb_writer_new(&w, target.c_str(), model, nullptr), 0);
  assert_int_equal(mvfit_glb_writer_add(w, poses.data(), trans.data(), 10), 0);
  assert_int_equal(mvfit_glb_writer_finish(w, nullptr, 0), MVFIT_EIO);
  mvfit_glb_writer_free(w);
  const std::vector<std::string> left = entries(d);
  assert_int_equal(left.size(), 1);
  assert_string_equal(left[0].c_str(), "take.glb");
  assert_int_equal(entries(target).size(), 1);

  // A folder that does not exist: EIO at the start.
  assert_int_equal(mvfit_glb_writer_new(&w, (tmpdir + "/no/such/take.glb").c_str(), model, nullptr),
                   MVFIT_EIO);
  assert_null(w);
  mvfit_model_free(model);
}

int setup(void**) {
  tmpdir = mvfit::testing::make_temp_dir("mvfit_glb_stream_");
  return tmpdir.empty() ? -1 : 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(tmpdir); }

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_same_bytes),
      cmocka_unit_test(test_rejected_batch),
      cmocka_unit_test(test_nothing_left),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
