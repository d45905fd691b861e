#include "io/results/glb_writer.hpp"

#include <cstring>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"
#include "io/results/glb_model.hpp"

namespace mvfit::io {

void write_glb(const std::string& path, const SkinData& s, const double* poses,
               const double* trans, int64_t num_frames, const GlbOptions& opt, const double* expressions) {
  if (!poses || !trans) fail(Errc::inval, "poses and trans must not be NULL");
  if (num_frames < 1) fail(Errc::inval, "a take needs at least one frame");
  tinygltf::Model m;
  glb::add_body(m, s, opt);
  const int nj = s.num_joints;
  const size_t F = static_cast<size_t>(num_frames);
  glb::check_finite(poses, 3 * nj * F, "poses");
  glb::check_finite(trans, 3 * F, "trans");
  const size_t E = static_cast<size_t>(opt.num_expression);
  if (expressions) glb::check_finite(expressions, E * F, "expressions");

  // The animation: times, a rotation track per joint, the root's translation,
  // all in memory (glb_stream.cpp spools them instead).
  const glb::AnimationLayout L = glb::add_animation(m, F, nj, opt.fps, opt.num_expression);
  auto& buf = m.buffers[0].data;
  buf.resize(L.end, 0);
  glb::Samples samples(nj, opt);
  std::vector<float> q(4 * static_cast<size_t>(nj));
  for (size_t f = 0; f < F; ++f) {
    const float t = glb::frame_time(f, opt.fps);
    std::memcpy(&buf[L.times + 4 * f], &t, 4);
    float root[3];
    samples.rotations(poses + f * 3 * nj, q.data());
    samples.root(s.rest_joints, trans + 3 * f, root);
    for (int k = 0; k < nj; ++k) std::memcpy(&buf[L.rotations + 16 * (f + F * k)], &q[4 * k], 16);
    std::memcpy(&buf[L.root + 12 * f], root, 12);
    for (size_t e = 0; e < E; ++e) {
      const float w = expressions ? static_cast<float>(expressions[E * f + e]) : 0.f;
      std::memcpy(&buf[L.weights + 4 * (E * f + e)], &w, 4);
    }
  }

  write_atomically(path, [&](const std::string& tmp) {
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToFile(&m, tmp, false, true, false, true))
      fail(Errc::io, path + ": cannot write the glTF file");
  });
}

}  // namespace mvfit::io
