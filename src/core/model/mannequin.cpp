// make_mannequin(): assembles the embedded default body model from the
// generator pieces (see mannequin_impl.hpp for the pipeline) and names its
// landmark vertices.
#include "core/model/mannequin.hpp"

#include <cmath>
#include <functional>

#include "core/common/error.hpp"
#include "core/model/mannequin_impl.hpp"

namespace mvfit {
namespace mannequin {
namespace {

constexpr double kGridSpacing = 0.02;  // ~5700 vertices

// The vertex maximizing score among those passing keep (design coordinates).
int best_vertex(const Mesh& m, const std::function<bool(const Vec3&)>& keep,
                const std::function<double(const Vec3&)>& score) {
  int best = -1;
  double bs = -1e30;
  for (size_t i = 0; i < m.v.size(); ++i) {
    if (!keep(m.v[i])) continue;
    const double sc = score(m.v[i]);
    if (sc > bs) {
      bs = sc;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) fail(Errc::internal, "mannequin: a landmark has no candidate vertex");
  return best;
}

int nearest_vertex(const Mesh& m, const Vec3& p) {
  return best_vertex(m, [](const Vec3&) { return true; },
                     [&](const Vec3& v) { return -(v - p).squaredNorm(); });
}

void add_landmarks(const Skeleton& s, const Mesh& m, Model& model) {
  auto add = [&](const char* name, int v) {
    model.landmark_names.push_back(name);
    model.landmark_vertices.push_back(v);
  };
  // Nose tip: the most forward point of the face on the midline.
  add("nose", best_vertex(
                  m, [](const Vec3& v) { return std::abs(v.x()) < 0.015 && v.y() > 1.55 && v.y() < 1.66; },
                  [](const Vec3& v) { return v.z(); }));
  // Eyes: the most forward vertex at each eye's spot (3.3 cm off the midline).
  for (double sx : {-1.0, 1.0})
    add(sx < 0 ? "right_eye" : "left_eye",
        best_vertex(m,
                    [&](const Vec3& v) {
                      return std::abs(v.x() - sx * 0.033) < 0.012 && std::abs(v.y() - 1.628) < 0.014;
                    },
                    [](const Vec3& v) { return v.z(); }));
  // Ears: the most lateral point of each ear.
  for (double sx : {-1.0, 1.0})
    add(sx < 0 ? "right_ear" : "left_ear",
        best_vertex(m,
                    [&](const Vec3& v) {
                      return v.x() * sx > 0.04 && std::abs(v.y() - 1.60) < 0.02 &&
                             std::abs(v.z() + 0.012) < 0.02;
                    },
                    [&](const Vec3& v) { return v.x() * sx; }));
  add("head_top", best_vertex(
                      m, [](const Vec3&) { return true; }, [](const Vec3& v) { return v.y(); }));
  // Toes and heel on the sole's outline: big toe medial-front, small toe
  // lateral-front, heel at the back (design points a little outside the foot).
  for (double sx : {1.0, -1.0}) {
    const char* pre = sx > 0 ? "left_" : "right_";
    const Vec3 big(sx * 0.098, s.floor_y + 0.02, 0.19), small(sx * 0.145, s.floor_y + 0.015, 0.13);
    const Vec3 heel(sx * 0.090, s.floor_y + 0.025, -0.12);
    add((std::string(pre) + "big_toe").c_str(), nearest_vertex(m, big));
    add((std::string(pre) + "small_toe").c_str(), nearest_vertex(m, small));
    add((std::string(pre) + "heel").c_str(), nearest_vertex(m, heel));
  }
}

}  // namespace
}  // namespace mannequin

Model make_mannequin() {
  using namespace mannequin;
  const Skeleton& s = skeleton();
  const Mesh mesh = build_mesh(s, kGridSpacing);
  const auto nbrs = vertex_neighbours(mesh);
  const int n = static_cast<int>(mesh.v.size());

  Model model;
  model.name = "mannequin";
  model.weights = skinning_weights(s, mesh, nbrs);
  model.j_regressor = joint_regressor(s, mesh, model.weights);
  model.shapedirs = shape_directions(s, mesh, model.weights);
  model.posedirs = MatX::Zero(3 * n, kNumPoseFeatures);
  model.parents.assign(s.parents.begin(), s.parents.end());
  model.v_template.resize(n, 3);
  for (int i = 0; i < n; ++i)
    model.v_template.row(i) = (mesh.v[i] + Vec3(0, kDesignToModelY, 0)).transpose();
  model.faces.resize(static_cast<Eigen::Index>(mesh.f.size()), 3);
  for (size_t f = 0; f < mesh.f.size(); ++f)
    for (int c = 0; c < 3; ++c) model.faces(static_cast<Eigen::Index>(f), c) = mesh.f[f][c];
  add_landmarks(s, mesh, model);
  validate(model);
  finalize(model);
  return model;
}

const Model& default_model() {
  static const Model model = make_mannequin();  // thread-safe static init
  return model;
}

}  // namespace mvfit
