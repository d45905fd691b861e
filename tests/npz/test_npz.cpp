// White-box tests of src/io/npz (reader against numpy-written fixtures, writer
// round trips) and of validate()/finalize() on in-memory models.
// argv[1]: directory with the fixtures of make_npz_fixtures.py; files this test
// writes go to argv[2] (read back by check_written.py).
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <string>

#include "core/common/error.hpp"
#include "core/model/model.hpp"
#include "io/npz/npz.hpp"
#include "npz/small_model.hpp"
#include "npz/npz_test_util.hpp"


using mvfit::Errc;
using mvfit::io::NpyArray;

std::string g_fix, g_out;

static std::string fix(const char* name) { return g_fix + "/" + name; }
static std::string outp(const char* name) { return g_out + "/" + name; }

static void expect_values(const NpyArray& a, std::vector<int64_t> shape, std::vector<double> v) {
  assert_true(a.shape == shape);
  assert_int_equal(a.data.size(), v.size());
  for (size_t k = 0; k < v.size(); ++k) assert_true(a.data[k] == v[k]);
}

static void check_zoo(const std::string& path) {
  auto z = mvfit::io::read_npz(path);
  assert_int_equal(z.size(), 21);
  expect_values(z.at("f4"), {2, 3}, {0, 0.5, 1, 1.5, 2, 2.5});
  assert_string_equal(z.at("f4").dtype.c_str(), "<f4");
  expect_values(z.at("f8be"), {2, 3}, {-2.5, -1.5, -0.5, 0.5, 1.5, 2.5});
  assert_string_equal(z.at("f8be").dtype.c_str(), ">f8");
  expect_values(z.at("f4be"), {2}, {1.25, -3.5});
  expect_values(z.at("i1"), {3}, {-128, 127, 0});
  expect_values(z.at("i2be"), {2}, {-2, 300});
  expect_values(z.at("i4"), {2, 2}, {-7, 8, 2147483647.0, -2147483648.0});
  expect_values(z.at("i8"), {2}, {-1099511627776.0, 1099511627777.0});
  expect_values(z.at("i8be"), {2}, {-5, 6});
  expect_values(z.at("u1"), {2}, {0, 255});
  expect_values(z.at("u2"), {1}, {65535});
  expect_values(z.at("u4"), {2}, {4294967295.0, 1});
  expect_values(z.at("u8be"), {1}, {8589934592.0});
  expect_values(z.at("b1"), {3}, {1, 0, 1});
  std::vector<double> seq(24);
  for (int k = 0; k < 24; ++k) seq[k] = k;
  expect_values(z.at("fortran"), {2, 3, 4}, seq);  // converted to C order
  expect_values(z.at("fortran_i4be"), {3, 2}, {0, 1, 2, 3, 4, 5});
  const NpyArray& u = z.at("uni");
  assert_true(u.shape == std::vector<int64_t>{3});
  assert_true(u.data.empty());
  assert_string_equal(u.strings[0].c_str(), "nose");
  assert_string_equal(u.strings[1].c_str(), "left_big_toe");
  assert_string_equal(u.strings[2].c_str(), "\xc3\xa9\xe2\x9c\x93");  // e-acute, check mark
  assert_string_equal(z.at("uni_be").strings[0].c_str(), "ab");
  assert_string_equal(z.at("uni_be").strings[1].c_str(), "c");
  assert_string_equal(z.at("bytes").strings[0].c_str(), "ab");
  assert_string_equal(z.at("bytes").strings[1].c_str(), "c");
  const NpyArray& uf = z.at("uni_fortran");
  assert_string_equal(uf.strings[1].c_str(), "bb");  // C order: [0][1]
  assert_string_equal(uf.strings[2].c_str(), "ccc");
  expect_values(z.at("scalar"), {}, {3.5});
  assert_int_equal(z.at("scalar").size(), 1);
  expect_values(z.at("empty"), {0, 3}, {});
}

static void test_numpy_dtypes(void**) { check_zoo(fix("dtypes.npz")); }
static void test_numpy_deflated(void**) { check_zoo(fix("dtypes_deflated.npz")); }

static void test_npy_versions(void**) {
  auto z = mvfit::io::read_npz(fix("versions.npz"));
  assert_int_equal(z.size(), 3);  // notes.txt is not an array
  std::vector<double> seq(12);
  for (int k = 0; k < 12; ++k) seq[k] = k;
  for (const char* k : {"v1", "v2", "v3"}) expect_values(z.at(k), {3, 4}, seq);
}

static void test_unsupported_dtypes(void**) {
  expect_error([] { mvfit::io::read_npz(fix("complex.npz")); }, Errc::shape, "c16");
  expect_error([] { mvfit::io::read_npz(fix("object.npz")); }, Errc::shape, "'o'");
  expect_error([] { mvfit::io::read_npz(fix("structured.npz")); }, Errc::shape, "structured");
  // A filtered read never decodes the members it was not asked for.
  assert_true(mvfit::io::read_npz(fix("object.npz"), {"other"}).empty());
}

static void test_malformed_members(void**) {
  expect_error([] { mvfit::io::read_npz(fix("bad_magic.npz")); }, Errc::format, "magic");
  expect_error([] { mvfit::io::read_npz(fix("bad_dict.npz")); }, Errc::format, "shap3");
  expect_error([] { mvfit::io::read_npz(fix("bad_version.npz")); }, Errc::format, "version 7");
  expect_error([] { mvfit::io::read_npz(fix("trailing.npz")); }, Errc::format, "unexpected bytes");
  expect_error([] { mvfit::io::read_npz(fix("short_member.npz")); }, Errc::truncated, "'x.npy'");
  expect_error([] { mvfit::io::read_npz(fix("short_header.npz")); }, Errc::truncated, "header");
}

static void test_not_npz(void**) {
  expect_error([] { mvfit::io::read_npz(fix("text.npz")); }, Errc::format, "not a zip");
  expect_error([] { mvfit::io::read_npz(fix("no_npy.npz")); }, Errc::format, "without .npy");
  expect_error([] { mvfit::io::read_npz(fix("does_not_exist.npz")); }, Errc::io, "cannot open");
  expect_error([] { mvfit::io::read_npz(g_fix); }, Errc::io, "directory");
}

static void test_write_read_roundtrip(void**) {
  std::map<std::string, NpyArray> in;
  auto num = [](std::vector<int64_t> s, std::vector<double> d, const char* t) {
    NpyArray a;
    a.shape = s;
    a.data = d;
    a.dtype = t;
    return a;
  };
  in["f8"] = num({2, 2}, {1e-300, -0.0, 3.25, 1e300}, "<f8");
  in["f4"] = num({3}, {0.5, -1.25, 3.0}, "<f4");
  in["i4"] = num({2}, {-2147483648.0, 2147483647.0}, "<i4");
  in["i8"] = num({1}, {-9007199254740992.0}, "<i8");
  in["u4"] = num({1}, {4294967295.0}, "<u4");
  in["u1"] = num({2}, {0, 255}, "|u1");
  in["b1"] = num({2}, {1, 0}, "|b1");
  in["scalar"] = num({}, {42.0}, "");
  in["empty"] = num({0, 5}, {}, "<f8");
  std::vector<int64_t> many(30000, 1);  // header > 65535 bytes: .npy version 2.0
  in["v2"] = num(many, {7.0}, "<f8");
  NpyArray s;
  s.shape = {2, 2};
  s.strings = {"a", "\xc3\xa9t\xc3\xa9", "", "left_big_toe"};
  in["uni"] = s;
  s.dtype = "|S";
  s.strings = {"x", "yy", "zzz", ""};
  in["bytes"] = s;
  const std::string p = outp("generic.npz");
  mvfit::io::write_npz(p, in);
  auto out = mvfit::io::read_npz(p);
  assert_int_equal(out.size(), in.size());
  for (const auto& [k, a] : in) {
    const NpyArray& b = out.at(k);
    assert_true(a.shape == b.shape);
    assert_true(a.data == b.data);
    assert_true(a.strings == b.strings);
  }
  assert_string_equal(out.at("uni").dtype.c_str(), "<U12");
  assert_string_equal(out.at("bytes").dtype.c_str(), "|S3");
  assert_string_equal(out.at("scalar").dtype.c_str(), "<f8");
  assert_string_equal(out.at("u1").dtype.c_str(), "|u1");
}

static bool dir_has_temp(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  bool found = false;
  while (struct dirent* e = readdir(d))
    if (std::strstr(e->d_name, ".tmp.")) found = true;
  closedir(d);
  return found;
}

static void test_write_errors(void**) {
  NpyArray a;
  a.shape = {3};
  a.data = {1, 2};
  expect_error([&] { mvfit::io::write_npz(outp("bad.npz"), {{"a", a}}); }, Errc::inval, "2 values");
  a.data = {1, 2.5, 3};
  a.dtype = "<i4";
  expect_error([&] { mvfit::io::write_npz(outp("bad.npz"), {{"a", a}}); }, Errc::inval, "index 1");
  a.dtype = "<f8";
  expect_error([&] { mvfit::io::write_npz(g_out + "/no/such/dir/x.npz", {{"a", a}}); }, Errc::io,
               "cannot");
  expect_error([&] { mvfit::io::write_npz(outp("bad.npz"), {}); }, Errc::inval, "no arrays");
  assert_false(dir_has_temp(g_out));
  assert_int_equal(access(outp("bad.npz").c_str(), F_OK), -1);
}

int npz_model_tests(void);  // test_model_npz.cpp
int npz_landmark_tests(void);  // test_model_landmarks.cpp

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s FIXTURE_DIR OUT_DIR\n", argv[0]);
    return 2;
  }
  g_fix = argv[1];
  g_out = argv[2];
  mkdir(g_out.c_str(), 0755);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_numpy_dtypes),      cmocka_unit_test(test_numpy_deflated),
      cmocka_unit_test(test_npy_versions),      cmocka_unit_test(test_unsupported_dtypes),
      cmocka_unit_test(test_malformed_members), cmocka_unit_test(test_not_npz),
      cmocka_unit_test(test_write_read_roundtrip), cmocka_unit_test(test_write_errors),
  };
  const int a = cmocka_run_group_tests_name("npz_arrays", tests, nullptr, nullptr);
  const int b = npz_model_tests();
  const int c = npz_landmark_tests();
  return a || b || c;
}
