// Private pieces of the mannequin generator (mannequin.hpp is the public face).
//
// The body is designed in "design coordinates": SMPL axes (+y up, +z front,
// +x the person's left) with the floor at y = 0. make_mannequin() shifts the
// finished model by kDesignToModelY so the origin sits near the body centre as
// in SMPL (pelvis joint at y ~ -0.22).
//
// Pipeline: skeleton + primitives (mannequin_skeleton.cpp) -> signed distance
// field (mannequin_sdf.cpp) -> surface-nets mesh, projected and relaxed
// (mannequin_mesh.cpp) -> skinning weights and joint regressor
// (mannequin_skin.cpp) -> shape directions (mannequin_shape.cpp) -> landmarks
// and assembly (mannequin.cpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "core/model/model.hpp"

namespace mvfit::mannequin {

using Vec3 = Eigen::Vector3d;

constexpr double kStature = 1.725;         // floor to head top at beta = 0 [m]
constexpr double kDesignToModelY = -1.17;  // design y (floor 0) -> model y

// Body part groups: a primitive belongs to one, and skinning labels of a vertex
// are restricted to the bones its group may use (keeps the left thigh from
// taking weight from the right thigh across the gap between the legs).
enum Group : int { kTrunk = 0, kLegL, kLegR, kArmL, kArmR, kNumGroups };

enum class PrimKind : int { round_cone, ellipsoid };

// One SDF primitive. Round cone: segment a-b with radii ra, rb. Ellipsoid:
// centre a, semi-axes radii. The point is first scaled by 1/scale about a
// (anisotropic cross-sections: flat hands, feet, forearms).
struct Primitive {
  PrimKind kind;
  Vec3 a, b;
  double ra, rb;
  Vec3 radii;
  Vec3 scale;
  double blend;  // smooth-union radius with everything before it [m]
  Group group;
  Vec3 box_lo, box_hi;  // conservative bounds (filled by finish_primitives)
};

// Each joint k owns the body segment from bone_a[k] to bone_b[k]: for inner
// joints that is joint -> child joint, for end joints joint -> tip (head top,
// finger tip, toe tip). Skinning, radial shape changes and the regressor ring
// all use these segments.
struct Skeleton {
  std::array<Vec3, kNumJoints> joints;
  std::array<Vec3, kNumJoints> bone_a, bone_b;
  std::array<int, kNumJoints> parents;
  std::vector<Primitive> prims;
  // Torso loft: elliptic cross-sections (y, half width, front z, back z),
  // interpolated with Catmull-Rom splines between keyframes.
  std::vector<std::array<double, 4>> loft;
  double floor_y = 0.0;
};

const Skeleton& skeleton();  // the designed body (built once)

// ---- signed distance field (negative inside) ----
double sdf(const Skeleton& s, const Vec3& p);
// The group of the primitive nearest to p (its raw distance is smallest).
Group nearest_group(const Skeleton& s, const Vec3& p);
// f(p) and its gradient by forward differences (4 evaluations).
double sdf_grad(const Skeleton& s, const Vec3& p, Vec3& grad);

// ---- mesh ----
struct Mesh {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
};
// Closed, oriented 2-manifold genus-0 surface of the SDF with grid spacing h.
// Throws Errc::internal if no grid offset gives a clean surface.
Mesh build_mesh(const Skeleton& s, double h);
// Vertex -> neighbouring vertices (sorted, unique).
std::vector<std::vector<int>> vertex_neighbours(const Mesh& m);
// Counts for the topology checks: edges used by other than one face per
// direction, and the Euler characteristic V - E + F.
struct Topology {
  int bad_edges = 0;
  int euler = 0;
  int components = 0;
};
Topology topology(const Mesh& m);
double signed_volume(const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& f);

// ---- skinning and joints ----
// Closest point parameter t in [0, 1] of p on segment a-b.
double segment_param(const Vec3& a, const Vec3& b, const Vec3& p);
MatX skinning_weights(const Skeleton& s, const Mesh& m,
                      const std::vector<std::vector<int>>& nbrs);
MatX joint_regressor(const Skeleton& s, const Mesh& m, const MatX& weights);

// ---- shape directions ----
constexpr int kNumShapeDirs = 10;
MatX shape_directions(const Skeleton& s, const Mesh& m, const MatX& weights);

}  // namespace mvfit::mannequin
