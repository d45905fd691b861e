// GlbStreamWriter: take.glb written frame by frame (glb_writer.hpp).
//
// A GLB is a 12-byte header, the JSON chunk, then the binary chunk; the JSON
// holds every length, so it is written last in time but first in the file:
// the frames' samples are spooled frame by frame (glb_spool.hpp), and finish()
// writes header + JSON + the body's bytes, then copies the samples into the
// animation's views. The JSON is tinygltf's own serialization of the same
// model, the one buffer's byteLength set to the full length, so the file is the
// one write_glb makes.
#include <cmath>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"
#include "io/results/glb_spool.hpp"

namespace mvfit::io {

struct GlbStreamWriter::Impl {
  std::string path;
  GlbOptions opt;
  tinygltf::Model model;  // made at finish: the body, then the animation
  std::unique_ptr<glb::TrackSpool> spool;
  bool broken = false, finished = false;

  Impl(std::string p, int nj, const GlbOptions& o) : path(std::move(p)), opt(o) {
    if (path.empty()) fail(Errc::inval, "output path is empty");
    if (nj < 1 || nj > 65535) fail(Errc::inval, "a skin needs 1 to 65535 joints");
    if (!(opt.fps > 0) || !std::isfinite(opt.fps)) fail(Errc::inval, "fps must be positive");
    if (opt.num_expression < 0 || opt.num_expression > 10000) fail(Errc::inval, "the expression count must be 0 to 10000");
    check_parent_writable(path);
    spool = std::make_unique<glb::TrackSpool>(path, nj, opt);
  }

  void write_file(const std::string& tmp, const double* J0) {
    const size_t F = spool->frames();
    const glb::AnimationLayout L = glb::add_animation(model, F, spool->joints(), opt.fps, opt.num_expression);
    const std::string head = glb::glb_head(model, L.end, path);
    const off_t base = static_cast<off_t>(head.size());
    glb::GlbFile out(tmp, path);
    const auto& body = model.buffers[0].data;
    out.put(0, head.data(), head.size());
    out.put(base, body.data(), body.size());
    const double fps = opt.fps;
    spool->copy(out, base, L, J0, [fps](size_t f) { return glb::frame_time(f, fps); });
    const unsigned char zeros[4] = {0, 0, 0, 0};
    if (L.end % 4) out.put(base + static_cast<off_t>(L.end), zeros, 4 - L.end % 4);
    out.close();
  }
};

GlbStreamWriter::GlbStreamWriter(std::string path, int num_joints, const GlbOptions& options)
    : impl_(std::make_unique<Impl>(std::move(path), num_joints, options)) {}

GlbStreamWriter::~GlbStreamWriter() = default;

void GlbStreamWriter::add(const double* poses, const double* trans, int64_t n, const double* expressions) {
  Impl& m = *impl_;
  if (m.finished) fail(Errc::inval, m.path + ": the writer is finished");
  if (m.broken) fail(Errc::io, m.path + ": an earlier write failed");
  if (n < 0) fail(Errc::inval, "the frame count must not be negative");
  if (n == 0) return;
  if (!poses || !trans) fail(Errc::inval, "poses and trans must not be NULL");
  const size_t nj = static_cast<size_t>(m.spool->joints()), N = static_cast<size_t>(n);
  glb::check_finite(poses, 3 * nj * N, "poses");
  glb::check_finite(trans, 3 * N, "trans");
  const size_t E = static_cast<size_t>(m.opt.num_expression);
  if (expressions) glb::check_finite(expressions, E * N, "expressions");
  // The animation alone (times, rotations, root, weights) must fit the GLB's
  // 4 GiB; said now rather than at the end.
  if ((static_cast<uint64_t>(frames_) + N) * (16 * nj + 16 + 4 * E) > glb::kGlbMax)
    fail(Errc::inval, m.path + ": the take is too long for one .glb (4 GiB)");
  for (size_t f = 0; f < N; ++f) {
    try {
      m.spool->add(poses + 3 * nj * f, trans + 3 * f, expressions ? expressions + E * f : nullptr);
    } catch (...) {
      m.broken = true;
      throw;
    }
    ++frames_;
  }
}

void GlbStreamWriter::finish(const SkinData& skin) {
  Impl& m = *impl_;
  if (m.finished) fail(Errc::inval, m.path + ": the writer is already finished");
  if (m.broken) fail(Errc::io, m.path + ": an earlier write failed");
  if (frames_ < 1) fail(Errc::inval, "a take needs at least one frame");
  if (skin.num_joints != m.spool->joints())
    fail(Errc::inval, "the skin has " + std::to_string(skin.num_joints) + " joints, the frames " +
                          std::to_string(m.spool->joints()));
  m.model = tinygltf::Model();
  glb::add_body(m.model, skin, m.opt);  // checks the skin; the writer stays usable if it throws
  try {
    write_atomically(m.path, [&](const std::string& tmp) { m.write_file(tmp, skin.rest_joints); });
  } catch (...) {
    m.broken = true;  // the model has its animation now: no second try
    throw;
  }
  m.finished = true;
  m.spool.reset();
}

}  // namespace mvfit::io
