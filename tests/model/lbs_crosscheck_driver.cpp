// Writes the inputs and the library's outputs for the numpy cross-check
// (lbs_reference.py): for each model, <dir>/<name>.npz (via save_model_npz) and
// <dir>/<name>_results.npz with betas, pose, trans and the library's vertices and
// joints from forward(), plus Kinematics' joints and points for some vertex ids.
// Usage: lbs_crosscheck_driver <dir>. Exit status non-zero on any failure.
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "common/random_model.hpp"
#include "core/model/kinematics.hpp"
#include "io/npz/default_model.hpp"
#include "io/npz/npz.hpp"

using namespace mvfit;

namespace {

io::NpyArray array(std::vector<int64_t> shape, std::vector<double> data) {
  io::NpyArray a;
  a.shape = std::move(shape);
  a.dtype = "<f8";
  a.data = std::move(data);
  return a;
}

void write_case(const Model& m, const std::string& dir, const std::string& name, uint64_t seed) {
  io::save_model_npz(m, dir + "/" + name + ".npz");
  const int n = m.num_vertices(), B = m.num_betas();
  testing::TestRng rng(seed);
  const int sets = 6;
  std::vector<double> betas(size_t(sets) * B, 0.0), pose(sets * (3 * kSmplJoints)), trans(sets * 3);
  std::vector<double> verts(size_t(sets) * n * 3), joints(sets * kSmplJoints * 3);
  std::vector<int> ids;
  for (int i = 0; i < 11; ++i) ids.push_back(rng.index(n));
  for (int i = 0; i < m.num_landmarks(); ++i) ids.push_back(m.landmark_vertices[i]);
  const int np = static_cast<int>(ids.size());
  std::vector<double> kin_j(sets * kSmplJoints * 3), kin_p(size_t(sets) * np * 3);
  for (int s = 0; s < sets; ++s) {
    // Set 0 is the rest pose; later sets use fewer betas (the rest stay zero).
    const int nb = s == 0 ? 0 : (s % 2 ? B : B / 2);
    for (int b = 0; b < nb; ++b) betas[size_t(s) * B + b] = rng.uniform(-2.5, 2.5);
    for (int k = 0; k < (3 * kSmplJoints); ++k)
      pose[s * (3 * kSmplJoints) + k] = s == 0 ? 0.0 : rng.uniform(-1.0, 1.0) * (s < 4 ? 0.8 : 2.0);
    for (int c = 0; c < 3; ++c) trans[s * 3 + c] = s == 0 ? 0.0 : rng.uniform(-2.0, 2.0);
    const double* bp = &betas[size_t(s) * B];
    forward(m, bp, nb, &pose[s * (3 * kSmplJoints)], &trans[s * 3], &verts[size_t(s) * n * 3],
            &joints[s * kSmplJoints * 3]);
    Kinematics kin(m, ids, nb);
    PoseEval ev = kin.make_eval();
    kin.evaluate(bp, &pose[s * (3 * kSmplJoints)], &trans[s * 3], false, ev);
    std::copy(ev.joints.data(), ev.joints.data() + kSmplJoints * 3, &kin_j[s * kSmplJoints * 3]);
    std::copy(ev.points.data(), ev.points.data() + np * 3, &kin_p[size_t(s) * np * 3]);
  }
  std::map<std::string, io::NpyArray> out;
  out["betas"] = array({sets, B}, betas);
  out["pose"] = array({sets, (3 * kSmplJoints)}, pose);
  out["trans"] = array({sets, 3}, trans);
  out["vertices"] = array({sets, n, 3}, verts);
  out["joints"] = array({sets, kSmplJoints, 3}, joints);
  out["kin_ids"] = array({np}, std::vector<double>(ids.begin(), ids.end()));
  out["kin_joints"] = array({sets, kSmplJoints, 3}, kin_j);
  out["kin_points"] = array({sets, np, 3}, kin_p);
  io::write_npz(dir + "/" + name + "_results.npz", out);
  std::printf("wrote %s (%d vertices, %d betas, %d parameter sets)\n", name.c_str(), n, B, sets);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output dir>\n", argv[0]);
    return 2;
  }
  try {
    const std::string dir = argv[1];
    testing::RandomModelOptions o;
    o.num_vertices = 300;
    o.num_betas = 10;
    o.posedirs_scale = 0.05;
    write_case(testing::make_random_model(o), dir, "random_model", 1);
    o.num_betas = 16;
    o.one_hot_weights = true;
    o.seed = 5;
    write_case(testing::make_random_model(o), dir, "random_model_onehot", 2);
    write_case(io::default_model(), dir, "makehuman", 3);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lbs_crosscheck_driver: %s\n", e.what());
    return 1;
  }
  return 0;
}
