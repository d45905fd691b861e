// Reads a .glb as a viewer plays it, from the file's own data (Debian's
// tinygltf, independent of mvfit's writer): every channel sampled at a time
// (STEP: the last key at or before it; LINEAR: the keys around it, clamped
// outside them), node world matrices down the node tree, morph weights and a
// skinned mesh's vertices. For the tests of mvfit's multi-person scene
// (test_glb_scene, test_cli_multi) and of expressions (test_glb_expression).
#pragma once

#include <tiny_gltf.h>  // Debian's libtinygltf (-I/usr/include/stb for its stb headers)

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace mvfit::testing {

class GlbScene {
 public:
  bool load(const std::string& path) {
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    return loader.LoadBinaryFromFile(&m, &err, &warn, path);
  }
  tinygltf::Model m;

  // The skin named `name` ("person_<id>"), or -1.
  int skin(const std::string& name) const {
    for (size_t s = 0; s < m.skins.size(); ++s)
      if (m.skins[s].name == name) return static_cast<int>(s);
    return -1;
  }

  // World matrices of every node at time t (animation 0).
  std::vector<Eigen::Matrix4d> world(double t) const {
    const size_t N = m.nodes.size();
    std::vector<std::vector<double>> T(N), R(N), S(N);
    for (size_t n = 0; n < N; ++n) T[n] = m.nodes[n].translation, R[n] = m.nodes[n].rotation, S[n] = m.nodes[n].scale;
    for (const auto& ch : m.animations.at(0).channels) {
      if (ch.target_path == "weights") continue;
      const auto& smp = m.animations[0].samplers[ch.sampler];
      const int d = ch.target_path == "rotation" ? 4 : 3;
      std::vector<double> v = sample(smp, t, d, ch.target_path == "rotation");
      (ch.target_path == "rotation" ? R : ch.target_path == "scale" ? S : T)[ch.target_node] = v;
    }
    std::vector<int> parent(N, -1);
    for (size_t n = 0; n < N; ++n)
      for (int c : m.nodes[n].children) parent[c] = static_cast<int>(n);
    std::vector<Eigen::Matrix4d> W(N);
    for (size_t n = 0; n < N; ++n) {
      W[n] = local(T[n], R[n], S[n]);
      for (int p = parent[n]; p >= 0; p = parent[p]) W[n] = local(T[p], R[p], S[p]) * W[n];
    }
    return W;
  }

  // The morph weights of a mesh node at time t: its weights channel's, else the mesh's defaults.
  std::vector<double> weights(int node, double t) const {
    const auto& mesh = m.meshes.at(static_cast<size_t>(m.nodes.at(static_cast<size_t>(node)).mesh));
    for (const auto& ch : m.animations.at(0).channels)
      if (ch.target_path == "weights" && ch.target_node == node)
        return sample(m.animations[0].samplers[ch.sampler], t, static_cast<int>(mesh.weights.size()), false);
    return mesh.weights;
  }

  // A skinned mesh node's vertices at time t as a viewer draws them: the
  // primitive's POSITION plus its morph targets by weight, then skinned with
  // the 4 joints and weights per vertex, the skin's inverse bind matrices and
  // the joints' world matrices. morph false: the targets left out.
  std::vector<Eigen::Vector3d> vertices(int node, double t, bool morph = true) const {
    const auto& n = m.nodes.at(static_cast<size_t>(node));
    const auto& prim = m.meshes.at(static_cast<size_t>(n.mesh)).primitives.at(0);
    const auto& skin = m.skins.at(static_cast<size_t>(n.skin));
    const size_t nv = m.accessors[prim.attributes.at("POSITION")].count;
    const float* pos = data<float>(prim.attributes.at("POSITION"));
    const uint16_t* jn = data<uint16_t>(prim.attributes.at("JOINTS_0"));
    const float* wt = data<float>(prim.attributes.at("WEIGHTS_0"));
    const float* ibm = data<float>(skin.inverseBindMatrices);
    const std::vector<double> w = weights(node, t);
    const std::vector<Eigen::Matrix4d> W = world(t);
    std::vector<Eigen::Vector3d> out(nv);
    for (size_t i = 0; i < nv; ++i) {
      Eigen::Vector4d v(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1.0), acc = Eigen::Vector4d::Zero();
      for (size_t e = 0; morph && e < prim.targets.size(); ++e) {
        const float* d = data<float>(prim.targets[e].at("POSITION"));
        for (int c = 0; c < 3; ++c) v[c] += w[e] * d[3 * i + c];
      }
      for (int k = 0; k < 4; ++k) {
        const int j = jn[4 * i + k];
        const Eigen::Matrix4d IB = Eigen::Map<const Eigen::Matrix4f>(ibm + 16 * j).cast<double>();
        acc += wt[4 * i + k] * (W[static_cast<size_t>(skin.joints[static_cast<size_t>(j)])] * IB * v);
      }
      out[i] = acc.head<3>();
    }
    return out;
  }

  template <class X>
  const X* data(int a) const {
    const auto& acc = m.accessors[a];
    const auto& bv = m.bufferViews[acc.bufferView];
    return reinterpret_cast<const X*>(&m.buffers[bv.buffer].data[bv.byteOffset + acc.byteOffset]);
  }

 private:
  std::vector<double> sample(const tinygltf::AnimationSampler& smp, double t, int d, bool quat) const {
    const float* in = data<float>(smp.input);
    const float* out = data<float>(smp.output);
    const size_t n = m.accessors[smp.input].count;
    const double eps = 1e-6;  // keys sit at frame times; t is one of them or between
    size_t k = 0;
    while (k + 1 < n && in[k + 1] <= t + eps) ++k;
    std::vector<double> v(out + d * k, out + d * k + d);
    if (smp.interpolation == "STEP" || k + 1 >= n || std::abs(in[k] - t) < eps || t < in[0]) return v;
    const double a = (t - in[k]) / (in[k + 1] - in[k]);
    for (int c = 0; c < d; ++c) v[c] = (1 - a) * v[c] + a * out[d * (k + 1) + c];
    if (quat) {
      double s = 0;
      for (double x : v) s += x * x;
      for (double& x : v) x /= std::sqrt(s);
    }
    return v;
  }

  static Eigen::Matrix4d local(const std::vector<double>& t, const std::vector<double>& q,
                               const std::vector<double>& s) {
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    if (q.size() == 4) M.topLeftCorner<3, 3>() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
    if (s.size() == 3) M.topLeftCorner<3, 3>() = M.topLeftCorner<3, 3>() * Eigen::Vector3d(s[0], s[1], s[2]).asDiagonal();
    if (t.size() == 3) M.topRightCorner<3, 1>() = Eigen::Vector3d(t[0], t[1], t[2]);
    return M;
  }
};

}  // namespace mvfit::testing
