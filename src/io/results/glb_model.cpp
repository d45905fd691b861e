#include "io/results/glb_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include "core/common/error.hpp"

namespace mvfit::io::glb {
namespace {

constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// Joints in an order where each parent precedes its children; throws tree errors.
std::vector<int> tree_order(const int32_t* parents, int nj) {
  if (nj < 1) fail(Errc::inval, "a skin needs at least one joint");
  if (parents[0] != -1) fail(Errc::tree, "parents[0] must be -1");
  std::vector<std::vector<int>> children(nj);
  for (int k = 1; k < nj; ++k) {
    if (parents[k] < 0 || parents[k] >= nj || parents[k] == k)
      fail(Errc::tree, "parents[" + std::to_string(k) + "] = " + std::to_string(parents[k]) +
                           " is not a joint");
    children[parents[k]].push_back(k);
  }
  std::vector<int> order{0};
  for (size_t i = 0; i < order.size(); ++i)
    for (int c : children[order[i]]) order.push_back(c);
  if (static_cast<int>(order.size()) != nj) fail(Errc::tree, "parents do not form a tree rooted at joint 0");
  return order;
}

// Appends raw bytes to the single buffer as a new (4-byte aligned) buffer view.
int add_view(tinygltf::Model& m, const void* data, size_t bytes, int target) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  if (target) v.target = target;
  const unsigned char* c = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), c, c + bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, int view, size_t offset, int component, int type,
                 size_t count, std::vector<double> mn = {}, std::vector<double> mx = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = offset;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(mn);
  a.maxValues = std::move(mx);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// Per-component min and max of n vectors of dimension d.
void min_max(const float* p, size_t n, int d, std::vector<double>& mn, std::vector<double>& mx) {
  mn.assign(d, 1e300);
  mx.assign(d, -1e300);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c) {
      mn[c] = std::min(mn[c], double(p[i * d + c]));
      mx[c] = std::max(mx[c], double(p[i * d + c]));
    }
}

void add_mesh(tinygltf::Model& m, const SkinData& s, const std::string& name) {
  const int64_t nv = s.num_vertices;
  std::vector<float> pos(3 * nv), nrm(3 * nv, 0.f);
  for (int64_t i = 0; i < 3 * nv; ++i) pos[i] = static_cast<float>(s.rest_vertices[i]);
  // Area-weighted vertex normals of the rest mesh.
  std::vector<Eigen::Vector3d> acc(nv, Eigen::Vector3d::Zero());
  auto V = [&](int i) { return Eigen::Vector3d(s.rest_vertices + 3 * i); };
  for (int64_t f = 0; f < s.num_faces; ++f) {
    int a = s.faces[3 * f], b = s.faces[3 * f + 1], c = s.faces[3 * f + 2];
    Eigen::Vector3d n = (V(b) - V(a)).cross(V(c) - V(a));
    acc[a] += n; acc[b] += n; acc[c] += n;
  }
  for (int64_t i = 0; i < nv; ++i) {
    Eigen::Vector3d n = acc[i].norm() > 0 ? acc[i].normalized() : Eigen::Vector3d(0, 1, 0);
    for (int c = 0; c < 3; ++c) nrm[3 * i + c] = static_cast<float>(n[c]);
  }
  // Top-4 influences per vertex, renormalized (glTF's JOINTS_0 / WEIGHTS_0).
  std::vector<uint16_t> jnt(4 * nv, 0);
  std::vector<float> wgt(4 * nv, 0.f);
  std::vector<int> idx(s.num_joints);
  for (int64_t i = 0; i < nv; ++i) {
    const double* w = s.weights + i * s.num_joints;
    std::iota(idx.begin(), idx.end(), 0);
    int keep = std::min(4, s.num_joints);
    std::partial_sort(idx.begin(), idx.begin() + keep, idx.end(),
                      [w](int x, int y) { return w[x] > w[y]; });
    double sum = 0;
    for (int k = 0; k < keep; ++k) sum += std::max(0.0, w[idx[k]]);
    for (int k = 0; k < keep; ++k) {
      const float wk = sum > 0 ? static_cast<float>(std::max(0.0, w[idx[k]]) / sum) : (k == 0);
      // An unused slot names joint 0: glTF requires zero-weight slots to (validator:
      // ACCESSOR_JOINTS_USED_ZERO_WEIGHT).
      jnt[4 * i + k] = wk > 0.f ? static_cast<uint16_t>(idx[k]) : 0;
      wgt[4 * i + k] = wk;
    }
  }
  std::vector<uint32_t> ind(3 * s.num_faces);
  // The accessor's bounds are the indices' own (glTF requires them exact): a
  // mesh may hold vertices no triangle uses (make_hands.py's fingertips).
  uint32_t imin = UINT32_MAX, imax = 0;
  for (int64_t i = 0; i < 3 * s.num_faces; ++i) {
    ind[i] = static_cast<uint32_t>(s.faces[i]);
    imin = std::min(imin, ind[i]);
    imax = std::max(imax, ind[i]);
  }

  std::vector<double> mn, mx;
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  int vi = add_view(m, ind.data(), ind.size() * 4, kElementArrayBuffer);
  prim.indices = add_accessor(m, vi, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                              ind.size(), {double(imin)}, {double(imax)});
  min_max(pos.data(), nv, 3, mn, mx);
  int vp = add_view(m, pos.data(), pos.size() * 4, kArrayBuffer);
  prim.attributes["POSITION"] =
      add_accessor(m, vp, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv, mn, mx);
  min_max(nrm.data(), nv, 3, mn, mx);
  int vn = add_view(m, nrm.data(), nrm.size() * 4, kArrayBuffer);
  prim.attributes["NORMAL"] =
      add_accessor(m, vn, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv, mn, mx);
  int vj = add_view(m, jnt.data(), jnt.size() * 2, kArrayBuffer);
  prim.attributes["JOINTS_0"] =
      add_accessor(m, vj, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, nv);
  int vw = add_view(m, wgt.data(), wgt.size() * 4, kArrayBuffer);
  prim.attributes["WEIGHTS_0"] =
      add_accessor(m, vw, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, nv);

  // Expressions as morph targets (glTF adds them to POSITION before skinning,
  // as SMPL-X adds expression offsets to the shaped template).
  std::vector<float> d(3 * nv);
  for (int e = 0; e < s.num_expression; ++e) {
    const double* src = s.expression_dirs + 3 * nv * e;
    for (int64_t i = 0; i < 3 * nv; ++i) d[i] = static_cast<float>(src[i]);
    min_max(d.data(), nv, 3, mn, mx);
    const int vd = add_view(m, d.data(), d.size() * 4, kArrayBuffer);
    prim.targets.push_back(
        {{"POSITION", add_accessor(m, vd, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv, mn, mx)}});
  }

  if (m.materials.empty()) {  // one material for every body
    tinygltf::Material mat;
    mat.name = "skin";
    mat.pbrMetallicRoughness.baseColorFactor = {0.80, 0.62, 0.50, 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    mat.doubleSided = true;
    m.materials.push_back(mat);
  }
  prim.material = 0;

  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(prim);
  if (s.num_expression > 0) {
    // Neutral by default; Blender's importer names shape keys from extras.targetNames.
    mesh.weights.assign(static_cast<size_t>(s.num_expression), 0.0);
    tinygltf::Value::Array names;
    for (int e = 0; e < s.num_expression; ++e) names.emplace_back("expression_" + std::to_string(e));
    tinygltf::Value::Object extras;
    extras["targetNames"] = tinygltf::Value(std::move(names));
    mesh.extras = tinygltf::Value(std::move(extras));
  }
  m.meshes.push_back(mesh);
}

// Add a view of `bytes` bytes at the (4-byte aligned) end of `*end`, whose
// data the caller provides later: the animation's, whose length the body's
// data does not depend on.
int add_view_later(tinygltf::Model& m, size_t* end, size_t bytes) {
  while (*end % 4) ++*end;
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = *end;
  v.byteLength = bytes;
  *end += bytes;
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

}  // namespace

void check_finite(const double* p, size_t n, const char* what) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i]))
      fail(Errc::nonfinite, std::string(what) + " value " + std::to_string(i) + " is not finite");
}

void check_skin(const SkinData& s, const GlbOptions& opt) {
  if (!s.rest_vertices || !s.faces || !s.weights || !s.rest_joints || !s.parents)
    fail(Errc::inval, "skin arrays must not be NULL");
  if (s.num_vertices < 3 || s.num_faces < 1) fail(Errc::inval, "the skin has no triangles");
  if (!(opt.fps > 0) || !std::isfinite(opt.fps)) fail(Errc::inval, "fps must be positive");
  const int nj = s.num_joints;
  if (nj > 65535) fail(Errc::inval, "too many joints for glTF JOINTS_0");
  if (!s.joint_names.empty() && static_cast<int>(s.joint_names.size()) != nj)
    fail(Errc::inval, "joint_names must name every joint");
  tree_order(s.parents, nj);
  if (s.num_expression != opt.num_expression)
    fail(Errc::inval, "the skin has " + std::to_string(s.num_expression) + " expression directions, the frames " +
                          std::to_string(opt.num_expression) + " expression values");
  if (s.num_expression < 0) fail(Errc::inval, "the expression count must not be negative");
  if (s.num_expression > 0) {
    if (!s.expression_dirs) fail(Errc::inval, "expression directions must not be NULL");
    check_finite(s.expression_dirs, 3 * static_cast<size_t>(s.num_vertices) * s.num_expression, "expression_dirs");
  }
  check_finite(s.rest_vertices, 3 * static_cast<size_t>(s.num_vertices), "rest_vertices");
  check_finite(s.weights, static_cast<size_t>(s.num_vertices) * nj, "weights");
  check_finite(s.rest_joints, 3 * static_cast<size_t>(nj), "rest_joints");
  for (int64_t i = 0; i < 3 * s.num_faces; ++i)
    if (s.faces[i] < 0 || s.faces[i] >= s.num_vertices)
      fail(Errc::inval, "face " + std::to_string(i / 3) + " refers to a vertex out of range");
}

void start_model(tinygltf::Model& m) {
  m.asset.version = "2.0";
  m.asset.generator = "mvfit";
  m.buffers.resize(1);
}

int append_body(tinygltf::Model& m, const SkinData& s, const std::string& name, const std::string& skin_name) {
  const int nj = s.num_joints;
  add_mesh(m, s, name);

  // Nodes: the skinned mesh, then one per joint. A Z-up world is rotated into
  // glTF's Y-up on the root's tracks (not by a wrapper node), so the rest
  // skeleton, the mesh and the inverse bind matrices all stay in the model frame.
  const int mesh_node = static_cast<int>(m.nodes.size()), first_joint = mesh_node + 1;
  tinygltf::Node body;
  body.name = name;
  body.mesh = static_cast<int>(m.meshes.size()) - 1;
  body.skin = static_cast<int>(m.skins.size());
  m.nodes.push_back(body);
  auto J = [&](int k) { return Eigen::Vector3d(s.rest_joints + 3 * k); };
  for (int k = 0; k < nj; ++k) {
    tinygltf::Node n;
    n.name = s.joint_names.empty() ? "joint_" + std::to_string(k) : s.joint_names[k];
    Eigen::Vector3d t = k == 0 ? J(0) : Eigen::Vector3d(J(k) - J(s.parents[k]));
    n.translation = {t.x(), t.y(), t.z()};
    for (int c = 1; c < nj; ++c)
      if (s.parents[c] == k) n.children.push_back(first_joint + c);
    m.nodes.push_back(n);
  }

  // Inverse bind matrices: the inverse of each joint's rest global transform,
  // a translation to the rest joint (SMPL's rest pose has no rotations).
  std::vector<float> ibm(16 * nj, 0.f);
  for (int k = 0; k < nj; ++k) {
    float* M = &ibm[16 * k];  // column-major
    M[0] = M[5] = M[10] = M[15] = 1.f;
    for (int c = 0; c < 3; ++c) M[12 + c] = static_cast<float>(-s.rest_joints[3 * k + c]);
  }
  tinygltf::Skin skin;
  skin.name = skin_name;
  int vi = add_view(m, ibm.data(), ibm.size() * 4, 0);
  skin.inverseBindMatrices = add_accessor(m, vi, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, nj);
  for (int k = 0; k < nj; ++k) skin.joints.push_back(first_joint + k);
  skin.skeleton = first_joint;
  m.skins.push_back(skin);
  return mesh_node;
}

void add_body(tinygltf::Model& m, const SkinData& s, const GlbOptions& opt) {
  check_skin(s, opt);
  start_model(m);
  const int node = append_body(m, s, "body", "skeleton");
  tinygltf::Scene scene;
  scene.name = "mvfit";
  scene.nodes = {node, node + 1};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
}

int add_data_view(tinygltf::Model& m, const void* data, size_t bytes) { return add_view(m, data, bytes, 0); }

int add_data_accessor(tinygltf::Model& m, int view, int type, size_t count, std::vector<double> mn,
                      std::vector<double> mx) {
  return add_accessor(m, view, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, type, count, std::move(mn), std::move(mx));
}

Samples::Samples(int num_joints, const GlbOptions& opt)
    : nj_(num_joints),
      // Rotation of -90 deg about x maps +z (up) to +y.
      Rw_(Eigen::AngleAxisd(opt.z_up ? -M_PI / 2 : 0.0, Eigen::Vector3d::UnitX()).toRotationMatrix()) {}

void Samples::rotations(const double* pose, float* quats) {
  for (int k = 0; k < nj_; ++k) {
    Eigen::Vector3d aa(pose + 3 * k);
    double ang = aa.norm();
    Eigen::Quaterniond q = ang > 1e-12 ? Eigen::Quaterniond(Eigen::AngleAxisd(ang, aa / ang))
                                       : Eigen::Quaterniond::Identity();
    if (k == 0) q = Eigen::Quaterniond(Rw_) * q;
    if (!prev_.empty()) {
      const float* p = &prev_[4 * k];
      if (p[0] * q.x() + p[1] * q.y() + p[2] * q.z() + p[3] * q.w() < 0) q.coeffs() *= -1;
    }
    float* o = quats + 4 * k;
    o[0] = float(q.x()); o[1] = float(q.y()); o[2] = float(q.z()); o[3] = float(q.w());
  }
  prev_.assign(quats, quats + 4 * nj_);
}

void Samples::root(const double* J0, const double* trans, float* out) const {
  Eigen::Vector3d r = Rw_ * (Eigen::Vector3d(J0) + Eigen::Vector3d(trans));
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(r[c]);
}

TrackLayout add_tracks(tinygltf::Model& m, tinygltf::Animation& anim, size_t* end, size_t F, int nj,
                       int first_joint, float t0, float t1, int num_expression) {
  TrackLayout L;
  int vt = add_view_later(m, end, 4 * F);
  L.times = m.bufferViews[vt].byteOffset;
  int in = add_accessor(m, vt, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, F, {double(t0)}, {double(t1)});
  int vr = add_view_later(m, end, 16 * F * nj);
  L.rotations = m.bufferViews[vr].byteOffset;
  for (int k = 0; k < nj; ++k) {
    tinygltf::AnimationSampler smp;
    smp.input = in;
    smp.output = add_accessor(m, vr, 16 * F * k, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, F);
    smp.interpolation = "LINEAR";
    anim.samplers.push_back(smp);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = first_joint + k;
    ch.target_path = "rotation";
    anim.channels.push_back(ch);
  }
  int vtr = add_view_later(m, end, 12 * F);
  L.root = m.bufferViews[vtr].byteOffset;
  tinygltf::AnimationSampler smp;
  smp.input = in;
  smp.output = add_accessor(m, vtr, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, F);
  smp.interpolation = "LINEAR";
  anim.samplers.push_back(smp);
  tinygltf::AnimationChannel ch;
  ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
  ch.target_node = first_joint;
  ch.target_path = "translation";
  anim.channels.push_back(ch);
  if (num_expression > 0) {
    const size_t E = static_cast<size_t>(num_expression);
    const int vw = add_view_later(m, end, 4 * F * E);
    L.weights = m.bufferViews[vw].byteOffset;
    smp.output = add_accessor(m, vw, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, F * E);
    anim.samplers.push_back(smp);
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = first_joint - 1;  // the mesh node
    ch.target_path = "weights";
    anim.channels.push_back(ch);
  }
  return L;
}

AnimationLayout add_animation(tinygltf::Model& m, size_t F, int nj, double fps, int num_expression) {
  size_t end = m.buffers[0].data.size();
  tinygltf::Animation anim;
  anim.name = "take";
  AnimationLayout L;
  static_cast<TrackLayout&>(L) =
      add_tracks(m, anim, &end, F, nj, 1, frame_time(0, fps), frame_time(F - 1, fps), num_expression);
  m.animations.push_back(anim);
  L.end = end;
  return L;
}

}  // namespace mvfit::io::glb
