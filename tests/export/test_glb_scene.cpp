// mvfit_glb_scene_writer (mvfit/export.h): several people in one .glb, read
// back with Debian's libtinygltf and played as a viewer would (GlbScene). Every
// person's joints at every frame it is in must be the model's forward pass of
// its own shape and pose; in every frame it is not in, its skeleton is scaled
// to nothing; people are interleaved, one has a gap, one enters late, one is in
// a single frame; streamed in batches of any size.
#include <mvfit/mvfit.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "export/glb_scene_reader.hpp"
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

struct Person {
  int32_t id;
  std::vector<std::pair<int, int>> runs;  // [begin, end) frames present
  std::vector<double> betas;
  bool in(int f) const {
    for (auto [b, e] : runs)
      if (f >= b && f < e) return true;
    return false;
  }
  std::vector<double> pose(int f) const {
    std::vector<double> p(72);
    for (int k = 0; k < 72; ++k) p[k] = 0.5 * std::sin(0.4 * f + 1.3 * k + id);
    return p;
  }
  std::vector<double> trans(int f) const { return {0.05 * f + id, 0.9 + 0.01 * id, -0.03 * f}; }
};

void check_scene(bool z_up) {
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  const int F = 14;
  const std::vector<Person> people = {{7, {{0, 14}}, {1.2, -0.8, 0.5}},
                                      {2, {{3, 6}, {9, 12}}, {-1.0, 0.4}},
                                      {4, {{13, 14}}, {}},
                                      {0, {{5, 11}}, {0.3, 0.3, 0.3, 0.3}}};
  const std::string path = tmpdir + (z_up ? "/scene_zup.glb" : "/scene.glb");
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  o.z_up = z_up ? 1 : 0;
  o.fps = 25;
  mvfit_glb_scene_writer* w = nullptr;
  assert_int_equal(mvfit_glb_scene_writer_new(&w, path.c_str(), model, &o), 0);
  // Frame by frame, people interleaved; person 0 in batches of 3.
  for (int f = 0; f < F; ++f)
    for (const Person& p : people) {
      if (!p.in(f)) continue;
      if (p.id == 0) {
        if ((f - 5) % 3 != 0) continue;
        const int n = std::min(3, 11 - f);
        std::vector<double> poses, trans;
        for (int i = 0; i < n; ++i) {
          auto a = p.pose(f + i), b = p.trans(f + i);
          poses.insert(poses.end(), a.begin(), a.end());
          trans.insert(trans.end(), b.begin(), b.end());
        }
        assert_int_equal(mvfit_glb_scene_writer_add(w, 0, f, poses.data(), trans.data(), n), 0);
        continue;
      }
      assert_int_equal(mvfit_glb_scene_writer_add(w, p.id, f, p.pose(f).data(), p.trans(f).data(), 1), 0);
    }
  for (const Person& p : people)
    assert_int_equal(mvfit_glb_scene_writer_set_shape(w, p.id, p.betas.data(), p.betas.size()), 0);
  assert_int_equal(mvfit_glb_scene_writer_finish(w), 0);
  mvfit_glb_scene_writer_free(w);

  mvfit::testing::GlbScene g;
  assert_true(g.load(path));
  assert_int_equal(g.m.skins.size(), people.size());
  assert_int_equal(g.m.meshes.size(), people.size());
  // People in id order.
  assert_string_equal(g.m.skins[0].name.c_str(), "person_0");
  assert_string_equal(g.m.skins[3].name.c_str(), "person_7");
  // glTF's Y-up from a Z-up world: (x, y, z) -> (x, z, -y).
  Eigen::Matrix3d Rw = Eigen::AngleAxisd(z_up ? -M_PI / 2 : 0.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  double worst = 0, hidden_extent = 0;
  int shown = 0, hidden = 0;
  mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
  assert_int_equal(mvfit_model_get_info(model, &info), 0);
  std::vector<double> v(3 * static_cast<size_t>(info.num_vertices)), j(72);
  for (int f = 0; f < F; ++f) {
    const std::vector<Eigen::Matrix4d> W = g.world(f / 25.0);
    for (const Person& p : people) {
      const int s = g.skin("person_" + std::to_string(p.id));
      assert_true(s >= 0);
      const auto& joints = g.m.skins[s].joints;
      assert_int_equal(joints.size(), 24);
      if (!p.in(f)) {  // hidden: every joint's matrix scaled to nothing
        ++hidden;
        for (int k : joints) hidden_extent = std::max(hidden_extent, W[k].topLeftCorner<3, 3>().norm());
        continue;
      }
      ++shown;
      assert_int_equal(mvfit_model_forward(model, p.betas.data(), p.betas.size(), p.pose(f).data(), p.trans(f).data(),
                                           v.data(), v.size(), j.data(), 72), 0);
      for (int k = 0; k < 24; ++k)
        worst = std::max(worst, (W[joints[k]].topRightCorner<3, 1>() - Rw * Eigen::Vector3d(&j[3 * k])).norm());
    }
  }
  std::printf("scene (%s): %d person-frames shown, joints within %.2g m of the forward pass; %d hidden, extent %.2g\n",
              z_up ? "Z-up" : "Y-up", shown, worst, hidden, hidden_extent);
  assert_int_equal(shown, 14 + 6 + 1 + 6);
  assert_int_equal(hidden, 4 * F - shown);
  // float32 storage (a float's step at 1-2 m is 1.2e-7 m), as test_export's
  // take: 1e-6 m, far below a wrong shape, pose or frame (millimetres).
  assert_true(worst < 1e-6);
  assert_true(hidden_extent == 0.0);
  mvfit_model_free(model);
}

void test_scene(void**) { check_scene(false); }
void test_scene_z_up(void**) { check_scene(true); }

// A person's tracks hold only its own frames; the scene lasts to the last
// frame anyone is in; refusals keep the writer usable, and an unfinished or
// failed writer leaves no file.
void test_scene_structure(void**) {
  mvfit_model* model = nullptr;
  assert_int_equal(mvfit_model_new_default(&model), 0);
  const std::string path = tmpdir + "/two.glb";
  mvfit_glb_scene_writer* w = nullptr;
  assert_int_equal(mvfit_glb_scene_writer_new(&w, path.c_str(), model, nullptr), 0);
  std::vector<double> pose(72 * 4, 0.1), trans(3 * 4, 0.5);
  assert_int_equal(mvfit_glb_scene_writer_add(w, 1, 2, pose.data(), trans.data(), 4), 0);  // frames 2-5
  assert_int_equal(mvfit_glb_scene_writer_add(w, 1, 4, pose.data(), trans.data(), 1), MVFIT_EINVAL);
  assert_true(std::string(mvfit_error_last()->message).find("does not follow") != std::string::npos);
  assert_int_equal(mvfit_glb_scene_writer_add(w, 3, 0, pose.data(), trans.data(), 2), 0);  // frames 0-1
  assert_int_equal(mvfit_glb_scene_writer_set_shape(w, 1, nullptr, 0), 0);
  assert_int_equal(mvfit_glb_scene_writer_finish(w), MVFIT_EINVAL);  // person 3 has no shape
  assert_true(std::string(mvfit_error_last()->message).find("person 3") != std::string::npos);
  assert_int_equal(mvfit_glb_scene_writer_set_shape(w, 3, nullptr, 0), 0);
  assert_int_equal(mvfit_glb_scene_writer_finish(w), 0);
  mvfit_glb_scene_writer_free(w);
  mvfit::testing::GlbScene g;
  assert_true(g.load(path));
  std::vector<size_t> keys;  // per root translation channel: its key count
  float last = 0;
  for (const auto& ch : g.m.animations[0].channels) {
    const auto& in = g.m.accessors[g.m.animations[0].samplers[ch.sampler].input];
    last = std::max(last, static_cast<float>(in.maxValues[0]));
    if (ch.target_path == "translation") keys.push_back(in.count);
  }
  assert_int_equal(keys.size(), 2);
  assert_int_equal(keys[0], 4);  // person 1 first (ids in order): its 4 frames
  assert_int_equal(keys[1], 2);
  assert_float_equal(last, 5 / 30.0, 1e-6);  // frame 5 at the default 30 fps
  // Freed unfinished: nothing at its path.
  const std::string p2 = tmpdir + "/unfinished.glb";
  assert_int_equal(mvfit_glb_scene_writer_new(&w, p2.c_str(), model, nullptr), 0);
  assert_int_equal(mvfit_glb_scene_writer_add(w, 0, 0, pose.data(), trans.data(), 1), 0);
  mvfit_glb_scene_writer_free(w);
  assert_true(std::fopen(p2.c_str(), "rb") == nullptr);
  mvfit_model_free(model);
}

int setup(void**) {
  tmpdir = mvfit::testing::make_temp_dir("mvfit_scene_");
  return tmpdir.empty() ? -1 : 0;
}

int teardown(void**) { return mvfit::testing::remove_temp_dir(tmpdir); }

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_scene),
      cmocka_unit_test(test_scene_z_up),
      cmocka_unit_test(test_scene_structure),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
