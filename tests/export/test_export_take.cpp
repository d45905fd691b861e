// mvfit/export.h's take writers and markers, through libmvfit.so:
//  - BVH: re-read by an independent parser (bvh_reader.hpp) and posed by its
//    own forward kinematics, it reproduces the model's joints to 1e-6 m (the
//    file keeps 1e-6 degrees and 1e-8 m) for random poses, near-gimbal-lock
//    angles and a Z-up world; Euler angles stay continuous through turns of
//    several revolutions; structure as Blender and MotionBuilder read it;
//  - .trc and CSV: re-read under OpenSim's rules (trc_reader.hpp), the points
//    come back to 1e-6 m (the files keep 1e-7 m), missing points as NaN;
//  - markers: a vertex marker is that posed vertex of the full mesh; blends
//    and normal offsets are where they should be;
//  - every bad input: its code, a message naming it, and no file.
#include <mvfit/mvfit.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

#include "common/capi_test.h"
#include "export/bvh_reader.hpp"
#include "export/trc_reader.hpp"

namespace {

mvfit_model* g_model = nullptr;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool file_exists(const std::string& p) { return std::ifstream(p).good(); }

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Random poses (up to ~1.5 rad per joint), one joint near each gimbal lock of
// the ZXY order (x = +-90 degrees), translations of a metre or two.
void random_take(int frames, unsigned seed, std::vector<double>& poses, std::vector<double>& trans) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5), t(-2, 2);
  poses.assign(72 * static_cast<size_t>(frames), 0.0);
  trans.assign(3 * static_cast<size_t>(frames), 0.0);
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < 72; ++i) poses[72 * f + i] = u(rng);
    for (int c = 0; c < 3; ++c) trans[3 * f + c] = t(rng);
    // Joint 18 (left elbow) about x by 90 degrees +- 1e-5, joint 19 by -90.
    poses[72 * f + 54] = M_PI / 2 + 1e-5 * u(rng), poses[72 * f + 55] = poses[72 * f + 56] = 0;
    poses[72 * f + 57] = -M_PI / 2, poses[72 * f + 58] = poses[72 * f + 59] = 0;
  }
}

// The model's joints for (betas, pose, trans), turned into BVH's axes and units.
std::vector<Eigen::Vector3d> model_joints(const std::vector<double>& betas, const double* pose, const double* trans,
                                          bool z_up, double scale) {
  std::vector<double> j(72);
  assert_int_equal(mvfit_model_forward(g_model, betas.data(), betas.size(), pose, trans, nullptr, 0, j.data(), 72), 0);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 24; ++k) {
    Eigen::Vector3d p(j[3 * k], j[3 * k + 1], j[3 * k + 2]);
    if (z_up) p = Eigen::Vector3d(p.x(), p.z(), -p.y());
    out.push_back(p * scale);
  }
  return out;
}

double bvh_error(const bvhtest::Bvh& b, const std::vector<double>& betas, const std::vector<double>& poses,
                 const std::vector<double>& trans, bool z_up, double scale) {
  double worst = 0;
  for (int f = 0; f < b.frames; ++f) {
    const auto got = b.pose(f);
    const auto want = model_joints(betas, &poses[72 * f], &trans[3 * f], z_up, scale);
    for (int k = 0; k < 24; ++k) {
      const char* name = nullptr;
      assert_int_equal(mvfit_model_joint_name(g_model, k, &name), 0);
      const int i = b.find(name);
      assert_true(i >= 0);
      worst = std::max(worst, (got[static_cast<size_t>(i)] - want[static_cast<size_t>(k)]).norm() / scale);
    }
  }
  return worst;
}

void test_bvh_reproduces_joints(void**) {
  const std::vector<double> betas{1.2, -0.8, 0.5};
  std::vector<double> poses, trans;
  random_take(40, 7, poses, trans);
  for (int z_up = 0; z_up <= 1; ++z_up)
    for (double scale : {100.0, 1.0}) {
      const std::string p = path_of("take.bvh");
      std::remove(p.c_str());
      mvfit_bvh_options o = MVFIT_BVH_OPTIONS_INIT;
      o.z_up = z_up;
      o.scale = scale;
      o.fps = 60;
      // Two batches through a writer.
      mvfit_bvh_writer* w = nullptr;
      assert_int_equal(mvfit_bvh_writer_new(&w, p.c_str(), g_model, betas.data(), betas.size(), &o), 0);
      assert_int_equal(mvfit_bvh_writer_add(w, poses.data(), trans.data(), 15), 0);
      assert_false(file_exists(p));  // nothing before finish
      assert_int_equal(mvfit_bvh_writer_add(w, &poses[72 * 15], &trans[3 * 15], 25), 0);
      assert_int_equal(mvfit_bvh_writer_finish(w), 0);
      mvfit_bvh_writer_free(w);
      const bvhtest::Bvh b = bvhtest::read_bvh(p);
      assert_int_equal(b.frames, 40);
      assert_true(std::abs(b.frame_time - 1.0 / 60) < 1e-8);
      const double err = bvh_error(b, betas, poses, trans, z_up, scale);
      if (err > 1e-6) fail_msg("z_up %d scale %g: joints off by %g m", z_up, scale, err);
    }
}

void test_bvh_structure(void**) {
  std::vector<double> poses(72, 0.0), trans(3, 0.0);
  const std::string p = path_of("rest.bvh");
  assert_int_equal(mvfit_bvh_write(p.c_str(), g_model, nullptr, 0, poses.data(), trans.data(), 1, nullptr), 0);
  const bvhtest::Bvh b = bvhtest::read_bvh(p);
  // 24 joints and 5 End Sites (head, hands, feet); the root at OFFSET 0 with
  // six channels, the rest three, all in the same ZXY order.
  int joints = 0, ends = 0;
  for (const auto& j : b.joints) {
    if (j.end_site) {
      ++ends;
      assert_int_equal(j.channels.size(), 0);
      continue;
    }
    ++joints;
    const std::vector<std::string> rot{"Zrotation", "Xrotation", "Yrotation"};
    if (j.parent < 0) {
      assert_true(j.offset.norm() == 0);
      const std::vector<std::string> root{"Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"};
      assert_true(j.channels == root);
    } else {
      assert_true(j.channels == rot);
    }
  }
  assert_int_equal(joints, 24);
  assert_int_equal(ends, 5);
  assert_true(std::abs(b.frame_time - 1.0 / 30) < 1e-8);
  // End Sites reach the ends of the body parts (centimetres, rest pose, Y up):
  // the top of the head 8-30 cm above the head joint, finger tips 5-25 cm
  // beyond the hands, toe tips 3-20 cm beyond the feet's joints.
  const auto pos = b.pose(0);
  for (size_t i = 0; i < b.joints.size(); ++i) {
    if (!b.joints[i].end_site) continue;
    const std::string& parent = b.joints[static_cast<size_t>(b.joints[i].parent)].name;
    const double len = b.joints[i].offset.norm();
    if (parent == "head") assert_true(len > 8 && len < 30 && b.joints[i].offset.y() > 0);
    else if (parent == "left_hand" || parent == "right_hand") {
      if (!(len > 5 && len < 25)) fail_msg("hand End Site %g cm", len);
    }
    else if (parent == "left_foot" || parent == "right_foot") assert_true(len > 3 && len < 20);
    else fail_msg("an End Site under %s", parent.c_str());
  }
  // The rest skeleton stands: the head above the pelvis by 40-80 cm.
  assert_true(pos[static_cast<size_t>(b.find("head"))].y() - pos[static_cast<size_t>(b.find("pelvis"))].y() > 40);
  // Text as the importers read it: tabs, "End Site", "Frame Time:".
  const std::string text = slurp(p);
  assert_true(text.rfind("HIERARCHY\nROOT pelvis\n{\n\tOFFSET 0.000000 0.000000 0.000000\n", 0) == 0);
  assert_true(text.find("\n\t\tEnd Site\n") != std::string::npos || text.find("\tEnd Site\n") != std::string::npos);
  assert_true(text.find("MOTION\nFrames: 1\nFrame Time: 0.03333333\n") != std::string::npos);
}

// A root spinning four times about y and a joint turning through 720 degrees:
// no angle may jump between frames (the writer keeps the triple nearest the
// previous frame), and the joints still come back exactly.
void test_bvh_angles_continuous(void**) {
  const int n = 200;
  std::vector<double> poses(72 * n, 0.0), trans(3 * n, 0.0);
  for (int f = 0; f < n; ++f) {
    const double a = 8 * M_PI * f / (n - 1);
    // The root about y by a (axis-angle wrapped to (-pi, pi]); the left
    // shoulder Rx(a / 2) Rz(0.2): two turns about a tilted axis.
    poses[72 * f + 1] = std::remainder(a, 2 * M_PI);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(a / 2, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())).toRotationMatrix();
    double Rr[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Rr[3 * r + c] = R(r, c);
    assert_int_equal(mvfit_rotation_from_matrix(&poses[72 * f + 3 * 16], Rr), 0);
  }
  const std::string p = path_of("spin.bvh");
  assert_int_equal(mvfit_bvh_write(p.c_str(), g_model, nullptr, 0, poses.data(), trans.data(), n, nullptr), 0);
  const bvhtest::Bvh b = bvhtest::read_bvh(p);
  double jump = 0;
  for (int f = 1; f < n; ++f)
    for (size_t c = 3; c < b.motion[0].size(); ++c) jump = std::max(jump, std::abs(b.motion[f][c] - b.motion[f - 1][c]));
  // 4 turns in 199 steps: 7.2 degrees a step for the root, the shoulder's
  // angles faster where its x angle nears 78 degrees (the tilt keeps it off
  // gimbal lock); a wrap or a flip to the other triple would be 180-360.
  if (jump > 45) fail_msg("an Euler angle jumps by %g degrees between frames", jump);
  assert_true(bvh_error(b, {}, poses, trans, false, 100) < 1e-6);
}

void test_bvh_bad_input(void**) {
  std::vector<double> poses(72 * 2, 0.1), trans(6, 0.0);
  const std::string p = path_of("bad.bvh");
  mvfit_bvh_writer* w = nullptr;
  expect_error(mvfit_bvh_writer_new(&w, p.c_str(), nullptr, nullptr, 0, nullptr), MVFIT_EINVAL, "model");
  assert_null(w);
  std::vector<double> many(20, 0.0);
  expect_error(mvfit_bvh_writer_new(&w, p.c_str(), g_model, many.data(), many.size(), nullptr), MVFIT_EINVAL, "num_betas");
  mvfit_bvh_options o = MVFIT_BVH_OPTIONS_INIT;
  o.version = 99;
  expect_error(mvfit_bvh_writer_new(&w, p.c_str(), g_model, nullptr, 0, &o), MVFIT_EVERSION, "mvfit_bvh_options");
  o = mvfit_bvh_options MVFIT_BVH_OPTIONS_INIT;
  o.fps = 0;
  expect_error(mvfit_bvh_writer_new(&w, p.c_str(), g_model, nullptr, 0, &o), MVFIT_EINVAL, "fps");
  o.fps = 30;
  o.scale = -1;
  expect_error(mvfit_bvh_writer_new(&w, p.c_str(), g_model, nullptr, 0, &o), MVFIT_EINVAL, "scale");
  expect_error(mvfit_bvh_writer_new(&w, path_of("no/such/dir.bvh"), g_model, nullptr, 0, nullptr), MVFIT_EIO, "does not exist");
  assert_int_equal(mvfit_bvh_writer_new(&w, p.c_str(), g_model, nullptr, 0, nullptr), 0);
  expect_error(mvfit_bvh_writer_finish(w), MVFIT_EINVAL, "no frame");
  poses[72 + 5] = kNaN;  // the second frame: the whole batch is refused
  expect_error(mvfit_bvh_writer_add(w, poses.data(), trans.data(), 2), MVFIT_ENONFINITE, "frame 1");
  expect_error(mvfit_bvh_writer_finish(w), MVFIT_EINVAL, "no frame");
  assert_int_equal(mvfit_bvh_writer_add(w, poses.data(), trans.data(), 1), 0);
  mvfit_bvh_writer_free(w);  // unfinished: nothing is left
  assert_false(file_exists(p));
  assert_int_equal(mvfit_bvh_writer_new(&w, p.c_str(), g_model, nullptr, 0, nullptr), 0);
  assert_int_equal(mvfit_bvh_writer_add(w, poses.data(), trans.data(), 1), 0);
  assert_int_equal(mvfit_bvh_writer_finish(w), 0);
  expect_error(mvfit_bvh_writer_add(w, poses.data(), trans.data(), 1), MVFIT_EINVAL, "finished");
  expect_error(mvfit_bvh_writer_finish(w), MVFIT_EINVAL, "finished");
  mvfit_bvh_writer_free(w);
  assert_true(bvhtest::read_bvh(p).frames == 1);
  expect_error(mvfit_bvh_write(p.c_str(), g_model, nullptr, 0, poses.data(), trans.data(), 0, nullptr), MVFIT_EINVAL, "num_frames");
  mvfit_bvh_writer_free(nullptr);
  mvfit_bvh_options_init(&o, 1);
  assert_true(o.scale == 100.0 && o.fps == 30.0 && o.z_up == 0);
  expect_error(mvfit_bvh_options_init(&o, 2), MVFIT_EVERSION, "mvfit_bvh_options");
}

// Three named points over frames 5, 6 and 8 (a gap), some missing.
struct Table {
  std::vector<const char*> names{"Nose", "LWrist", "RASI"};
  std::vector<int64_t> frames{5, 6, 8};
  std::vector<double> pts;
  Table() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int i = 0; i < 27; ++i) pts.push_back(u(rng));
    for (int c = 0; c < 3; ++c) pts[9 * 0 + 3 * 1 + c] = kNaN;  // LWrist missing in frame 5
    pts[9 * 2 + 3 * 2 + 1] = kNaN;                              // RASI (the last) missing in frame 8
  }
};

void test_trc_as_opensim_reads_it(void**) {
  const Table t;
  mvfit_points_options defaults;  // the documented defaults: Y-up as given, 30 fps, metres
  assert_int_equal(mvfit_points_options_init(&defaults, MVFIT_POINTS_OPTIONS_VERSION), 0);
  assert_true(defaults.version == MVFIT_POINTS_OPTIONS_VERSION && defaults.z_up == 0 && defaults.fps == 30.0 &&
              defaults.millimetres == 0 && defaults.reserved_ == 0);
  for (int z_up = 0; z_up <= 1; ++z_up)
    for (int mm = 0; mm <= 1; ++mm) {
      const std::string p = path_of("m.trc");
      mvfit_points_options o = defaults;
      o.fps = 60;
      o.z_up = z_up;
      o.millimetres = mm;
      assert_int_equal(mvfit_points_write(p.c_str(), MVFIT_POINTS_TRC, t.names.data(), 3, t.frames.data(), t.pts.data(), 3, &o), 0);
      const trctest::Trc r = trctest::read_trc(p);
      assert_string_equal(r.meta.at("DataRate").c_str(), "60");
      assert_string_equal(r.meta.at("CameraRate").c_str(), "60");
      assert_string_equal(r.meta.at("NumFrames").c_str(), "3");
      assert_string_equal(r.meta.at("NumMarkers").c_str(), "3");
      assert_string_equal(r.meta.at("Units").c_str(), mm ? "mm" : "m");
      assert_string_equal(r.meta.at("OrigDataStartFrame").c_str(), "5");
      assert_true(r.markers == std::vector<std::string>({"Nose", "LWrist", "RASI"}));
      assert_true(r.frame == std::vector<long>({5, 6, 8}));
      assert_true(std::abs(r.time[2] - 8.0 / 60) < 1e-6);
      const double unit = mm ? 1000 : 1;
      for (int f = 0; f < 3; ++f)
        for (int m = 0; m < 3; ++m) {
          const double* in = &t.pts[9 * f + 3 * m];
          const bool missing = std::isnan(in[0]) || std::isnan(in[1]) || std::isnan(in[2]);
          const double want[3] = {z_up ? in[1] : in[0], z_up ? in[2] : in[1], z_up ? in[0] : in[2]};
          for (int c = 0; c < 3; ++c) {
            const double got = r.data[f][3 * m + c] / unit;
            if (missing) assert_true(std::isnan(got));
            else assert_true(std::abs(got - want[c]) < 1e-6);
          }
        }
      const std::string text = slurp(p);
      assert_true(text.rfind("PathFileType\t4\t(X/Y/Z)\tm.trc\n", 0) == 0);
    }
}

void test_csv(void**) {
  const Table t;
  const std::string p = path_of("p.csv");
  mvfit_points_writer* w = nullptr;
  assert_int_equal(mvfit_points_writer_new(&w, p.c_str(), MVFIT_POINTS_CSV, t.names.data(), 3, nullptr), 0);
  assert_int_equal(mvfit_points_writer_add(w, nullptr, t.pts.data(), 2), 0);  // frames 0, 1
  const int64_t later = 4;
  assert_int_equal(mvfit_points_writer_add(w, &later, &t.pts[18], 1), 0);
  assert_int_equal(mvfit_points_writer_finish(w), 0);
  mvfit_points_writer_free(w);
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  assert_string_equal(line.c_str(), "frame,time,Nose_x,Nose_y,Nose_z,LWrist_x,LWrist_y,LWrist_z,RASI_x,RASI_y,RASI_z");
  int row = 0;
  while (std::getline(in, line)) {
    auto f = trctest::split(line, ",", false);
    if (!line.empty() && line.back() == ',') f.push_back("");  // CSV: a trailing comma ends an empty field
    assert_int_equal(f.size(), 11);
    assert_int_equal(std::stol(f[0]), row < 2 ? row : 4);
    const int src = row;  // rows 0, 1, 2 of the table
    for (int i = 0; i < 9; ++i) {
      const double* pt = &t.pts[9 * src + 3 * (i / 3)];
      const bool missing = std::isnan(pt[0]) || std::isnan(pt[1]) || std::isnan(pt[2]);
      if (missing) assert_true(f[2 + i].empty());
      else assert_true(std::abs(std::stod(f[2 + i]) - t.pts[9 * src + i]) < 1e-6);
    }
    ++row;
  }
  assert_int_equal(row, 3);
}

void test_points_bad_input(void**) {
  const Table t;
  const std::string p = path_of("bad.trc");
  mvfit_points_writer* w = nullptr;
  const char* dup[] = {"A", "B", "A"};
  expect_error(mvfit_points_writer_new(&w, p.c_str(), MVFIT_POINTS_TRC, dup, 3, nullptr), MVFIT_EINVAL, "'A' appears twice");
  const char* space[] = {"Left Wrist"};
  expect_error(mvfit_points_writer_new(&w, p.c_str(), MVFIT_POINTS_TRC, space, 1, nullptr), MVFIT_EINVAL, "'Left Wrist'");
  expect_error(mvfit_points_writer_new(&w, p.c_str(), 7, t.names.data(), 3, nullptr), MVFIT_EINVAL, "format");
  expect_error(mvfit_points_writer_new(&w, p.c_str(), MVFIT_POINTS_TRC, t.names.data(), 0, nullptr), MVFIT_EINVAL, "at least one");
  mvfit_points_options o = MVFIT_POINTS_OPTIONS_INIT;
  o.version = 0;
  expect_error(mvfit_points_writer_new(&w, p.c_str(), MVFIT_POINTS_TRC, t.names.data(), 3, &o), MVFIT_EVERSION, "mvfit_points_options");
  assert_null(w);
  assert_int_equal(mvfit_points_writer_new(&w, p.c_str(), MVFIT_POINTS_TRC, t.names.data(), 3, nullptr), 0);
  expect_error(mvfit_points_writer_finish(w), MVFIT_EINVAL, "no frame");
  const int64_t backwards[] = {5, 5};
  expect_error(mvfit_points_writer_add(w, backwards, t.pts.data(), 2), MVFIT_EINVAL, "frames must increase");
  std::vector<double> inf = t.pts;
  inf[4] = INFINITY;
  expect_error(mvfit_points_writer_add(w, t.frames.data(), inf.data(), 3), MVFIT_ENONFINITE, "infinite");
  assert_int_equal(mvfit_points_writer_add(w, t.frames.data(), t.pts.data(), 3), 0);  // nothing of the bad batches
  assert_int_equal(mvfit_points_writer_finish(w), 0);
  mvfit_points_writer_free(w);
  assert_int_equal(trctest::read_trc(p).data.size(), 3);
  assert_int_equal(mvfit_points_writer_new(&w, path_of("x.trc"), MVFIT_POINTS_TRC, t.names.data(), 3, nullptr), 0);
  mvfit_points_writer_free(w);
  assert_false(file_exists(path_of("x.trc")));
}

// The full mesh, posed: the reference for markers.
std::vector<double> full_mesh(const std::vector<double>& betas, const double* pose, const double* trans) {
  const int nv = mvfit_model_num_vertices(g_model);
  std::vector<double> v(3 * static_cast<size_t>(nv));
  assert_int_equal(mvfit_model_forward(g_model, betas.data(), betas.size(), pose, trans, v.data(), v.size(), nullptr, 0), 0);
  return v;
}

void test_markers(void**) {
  const int nv = mvfit_model_num_vertices(g_model);
  // A vertex, a point on the face of vertices 100-102, and vertex 5000 lifted
  // 1 cm off the skin.
  size_t nf = 0;
  assert_int_equal(mvfit_model_faces(g_model, nullptr, 0, &nf), 0);
  std::vector<int32_t> faces(3 * nf);
  assert_int_equal(mvfit_model_faces(g_model, faces.data(), faces.size(), &nf), 0);
  const int32_t* f0 = &faces[3 * 1000];
  mvfit_marker_desc d[3] = {};
  d[0].name = "V42";
  d[0].vertices[0] = 42, d[0].vertices[1] = d[0].vertices[2] = -1;
  d[0].weights[0] = 1;
  d[1].name = "TRI";
  for (int s = 0; s < 3; ++s) d[1].vertices[s] = f0[s], d[1].weights[s] = s == 0 ? 0.5 : 0.25;
  d[2].name = "LIFT";
  d[2].vertices[0] = 5000, d[2].vertices[1] = d[2].vertices[2] = -1;
  d[2].weights[0] = 1;
  d[2].offset = 0.01;
  mvfit_marker_set* set = nullptr;
  assert_int_equal(mvfit_marker_set_new(&set, g_model, d, 3), 0);
  size_t n = 0;
  assert_int_equal(mvfit_marker_set_count(&n, set), 0);
  assert_int_equal(n, 3);
  const char* name = nullptr;
  assert_int_equal(mvfit_marker_set_name(&name, set, 1), 0);
  assert_string_equal(name, "TRI");
  std::vector<double> betas{0.7, -1.1}, pose(72), trans{0.3, -0.2, 1.0};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (double& p : pose) p = u(rng);
  std::vector<double> out(9);
  size_t count = 0;
  assert_int_equal(mvfit_marker_set_positions(nullptr, 0, &count, set, nullptr, 0, nullptr, nullptr), 0);
  assert_int_equal(count, 3);
  expect_error(mvfit_marker_set_positions(out.data(), 2, &count, set, nullptr, 0, nullptr, nullptr), MVFIT_EBUFSIZE, "capacity");
  assert_int_equal(mvfit_marker_set_positions(out.data(), 3, &count, set, betas.data(), betas.size(), pose.data(), trans.data()), 0);
  const std::vector<double> v = full_mesh(betas, pose.data(), trans.data());
  for (int c = 0; c < 3; ++c) {
    assert_true(std::abs(out[c] - v[3 * 42 + c]) < 1e-9);
    const double tri = 0.5 * v[3 * f0[0] + c] + 0.25 * v[3 * f0[1] + c] + 0.25 * v[3 * f0[2] + c];
    assert_true(std::abs(out[3 + c] - tri) < 1e-9);
  }
  // The lifted marker: 1 cm from its vertex, outward (away from the body's
  // other vertices nearby: its direction agrees with the normal of a face
  // around the vertex).
  Eigen::Vector3d lift(out[6] - v[3 * 5000], out[7] - v[3 * 5000 + 1], out[8] - v[3 * 5000 + 2]);
  assert_true(std::abs(lift.norm() - 0.01) < 1e-9);
  for (size_t f = 0; f < nf; ++f) {
    const int32_t* t = &faces[3 * f];
    if (t[0] != 5000 && t[1] != 5000 && t[2] != 5000) continue;
    Eigen::Vector3d a(&v[3 * t[0]]), b(&v[3 * t[1]]), c(&v[3 * t[2]]);
    assert_true((b - a).cross(c - a).normalized().dot(lift.normalized()) > 0.5);
  }
  mvfit_marker_set_free(set);
  (void)nv;
}

void write_file(const std::string& rel, const std::string& text) { std::ofstream(path_of(rel.c_str())) << text; }

void test_marker_files(void**) {
  const int nv = mvfit_model_num_vertices(g_model);
  mvfit_marker_set* set = nullptr;
  write_file("ok.json", "{\"format\": \"mvfit-markers-1\", \"num_vertices\": " + std::to_string(nv) +
                            ", \"markers\": [{\"name\": \"RASI\", \"vertex\": 10},"
                            " {\"name\": \"C7\", \"vertices\": [1, 2, 3], \"weights\": [0.2, 0.3, 0.5], \"offset\": 0.012},"
                            " {\"name\": \"MID\", \"vertices\": [4, 5]}]}");
  assert_int_equal(mvfit_marker_set_load(&set, path_of("ok.json"), g_model), 0);
  size_t n = 0;
  mvfit_marker_set_count(&n, set);
  assert_int_equal(n, 3);
  mvfit_marker_set_free(set);
  struct Bad {
    const char* text;
    int code;
    const char* needle;
  };
  const std::string big = std::to_string(nv + 5);
  const std::vector<Bad> bad = {
      {"{\"markers\": [{\"name\": \"RASI\", \"vertex\": BIG}]}", MVFIT_EINVAL, "marker 'RASI': vertex BIG does not exist"},
      {"{\"markers\": [{\"name\": \"A\", \"vertex\": 1}, {\"name\": \"A\", \"vertex\": 2}]}", MVFIT_EINVAL, "'A' appears twice"},
      {"{\"markers\": [{\"name\": \"A\", \"vertices\": [1, 2], \"weights\": [0.5, 0.6]}]}", MVFIT_EINVAL, "sum to"},
      {"{\"markers\": [{\"name\": \"A\", \"vertx\": 1}]}", MVFIT_EFORMAT, "unknown key \"vertx\""},
      {"{\"markers\": [{\"name\": \"A\"}]}", MVFIT_EMISSING, "give \"vertex\" or \"vertices\""},
      {"{\"markers\": [{\"vertex\": 3}]}", MVFIT_EMISSING, "no \"name\""},
      {"{\"markers\": []}", MVFIT_EINVAL, "empty"},
      {"{\"markerz\": []}", MVFIT_EFORMAT, "unknown key \"markerz\""},
      {"{\"markers\": [{\"name\": \"A\", \"vertex\": 1}], \"num_vertices\": 6890}", MVFIT_EINVAL, "made for a model with 6890 vertices"},
      {"{\"markers\": [{\"name\": \"A B\", \"vertex\": 1}]}", MVFIT_EINVAL, "'A B'"},
      {"{\"markers\": [{\"name\": \"A\", \"vertex\": 1, \"offset\": 3}]}", MVFIT_EINVAL, "more than 0.2 m"},
      {"{\"markers\": [{\"name\": \"A\", \"vertex\": -1}]}", MVFIT_EINVAL, "vertex -1 does not exist"},
      {"{\"markers\": [{\"name\": \"A\", \"vertex\": 1.5}]}", MVFIT_EFORMAT, "not an integer"},
      {"{\"markers\": [{\"name\": \"A\", \"vertex\": 1,", MVFIT_EFORMAT, "not valid JSON"},
      {"{\"format\": \"other\", \"markers\": []}", MVFIT_EFORMAT, "mvfit-markers-1"},
  };
  for (const Bad& b : bad) {
    std::string text = b.text, needle = b.needle;
    for (std::string* s : {&text, &needle})
      for (size_t at; (at = s->find("BIG")) != std::string::npos;) s->replace(at, 3, big);
    write_file("bad.json", text);
    expect_error(mvfit_marker_set_load(&set, path_of("bad.json"), g_model), b.code, needle.c_str());
    assert_null(set);
    expect_error(mvfit_marker_set_load(&set, path_of("bad.json"), g_model), b.code, "bad.json");
  }
  expect_error(mvfit_marker_set_load(&set, path_of("absent.json"), g_model), MVFIT_EIO, "absent.json");
  mvfit_marker_desc d{};
  d.name = "X";
  d.vertices[0] = nv, d.vertices[1] = d.vertices[2] = -1;
  d.weights[0] = 1;
  expect_error(mvfit_marker_set_new(&set, g_model, &d, 1), MVFIT_EINVAL, "does not exist");
  expect_error(mvfit_marker_set_new(&set, nullptr, &d, 1), MVFIT_EINVAL, "model");
  d.vertices[0] = 1;
  d.reserved_ = 1;
  expect_error(mvfit_marker_set_new(&set, g_model, &d, 1), MVFIT_EINVAL, "reserved_");
  mvfit_marker_set_free(nullptr);
}

int setup(void**) {
  if (scratch_open("export_take") != 0) return -1;
  return mvfit_model_new_default(&g_model);
}

int teardown(void**) {
  mvfit_model_free(g_model);
  return scratch_remove();
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bvh_reproduces_joints), cmocka_unit_test(test_bvh_structure),
      cmocka_unit_test(test_bvh_angles_continuous), cmocka_unit_test(test_bvh_bad_input),
      cmocka_unit_test(test_trc_as_opensim_reads_it), cmocka_unit_test(test_csv),
      cmocka_unit_test(test_points_bad_input),    cmocka_unit_test(test_markers),
      cmocka_unit_test(test_marker_files),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
