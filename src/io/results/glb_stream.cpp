// GlbStreamWriter: take.glb written frame by frame (glb_writer.hpp).
//
// A GLB is a 12-byte header, the JSON chunk, then the binary chunk; the JSON
// holds every length, so it is written last in time but first in the file:
// the frames' samples are spooled frame by frame (one record per frame), and
// finish() writes header + JSON + the body's bytes, then copies the samples into
// the animation's views (rotations are stored joint by joint, so each block of
// spooled frames is scattered to J places). The JSON is tinygltf's own
// serialization of the same model, the one buffer's byteLength set to the full
// length, so the file is the one write_glb makes.
#include <sys/types.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"
#include "io/results/glb_model.hpp"

namespace mvfit::io {

namespace {

std::string io_reason() { return std::strerror(errno); }

void put_u32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

uint32_t get_u32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

// The largest file a GLB's 32-bit lengths can describe.
constexpr uint64_t kGlbMax = 0xFFFFFFFFull;

}  // namespace

struct GlbStreamWriter::Impl {
  std::string path;
  GlbOptions opt;
  tinygltf::Model model;  // made at finish: the body, then the animation
  glb::Samples samples;
  std::FILE* spool = nullptr;
  // Per frame: 4J float quaternions, then the 3 double translations (the root's
  // track needs the shape's rest root joint, known at finish).
  size_t record = 0;
  std::vector<unsigned char> rec;
  bool broken = false, finished = false;

  Impl(std::string p, int nj, const GlbOptions& o) : path(std::move(p)), opt(o), samples(nj, o) {
    if (path.empty()) fail(Errc::inval, "output path is empty");
    if (nj < 1 || nj > 65535) fail(Errc::inval, "a skin needs 1 to 65535 joints");
    if (!(opt.fps > 0) || !std::isfinite(opt.fps)) fail(Errc::inval, "fps must be positive");
    check_parent_writable(path);
    record = 16 * static_cast<size_t>(nj) + 3 * sizeof(double);
    rec.resize(record);
    spool = spool_beside(path);
  }
  ~Impl() {
    if (spool) std::fclose(spool);
  }

  // The JSON chunk's text for F frames (before its padding).
  std::string json(const glb::AnimationLayout& L) {
    std::vector<unsigned char> body;
    body.swap(model.buffers[0].data);  // serialized without data: byteLength 0, no BIN chunk
    std::ostringstream os;
    tinygltf::TinyGLTF w;
    const bool ok = w.WriteGltfSceneToStream(&model, os, false, true);
    body.swap(model.buffers[0].data);
    if (!ok) fail(Errc::io, path + ": cannot serialize the glTF model");
    const std::string glb = os.str();
    if (glb.size() < 20 || glb.compare(0, 4, "glTF") != 0) fail(Errc::internal, "unexpected GLB from tinygltf");
    std::string text = glb.substr(20, get_u32(glb, 12));
    while (!text.empty() && text.back() == ' ') text.pop_back();  // tinygltf's padding
    const std::string empty = "\"buffers\":[{\"byteLength\":0}]";
    const size_t at = text.find(empty);
    // A key in quotes cannot occur inside a JSON string (its quotes are escaped).
    if (at == std::string::npos || text.find(empty, at + 1) != std::string::npos)
      fail(Errc::internal, "unexpected buffers in tinygltf's JSON");
    text.replace(at, empty.size(), "\"buffers\":[{\"byteLength\":" + std::to_string(L.end) + "}]");
    return text;
  }

  void write_file(const std::string& tmp, size_t F, const double* J0) {
    const int nj = samples.joints();
    const glb::AnimationLayout L = glb::add_animation(model, F, nj, opt.fps);
    const std::string text = json(L);
    const size_t jpad = (4 - text.size() % 4) % 4, bpad = (4 - L.end % 4) % 4;
    const uint64_t total = 12 + 8 + text.size() + jpad + 8 + L.end + bpad;
    if (total > kGlbMax) fail(Errc::inval, path + ": the take is too long for one .glb (4 GiB)");
    std::string head = "glTF";
    put_u32(head, 2);
    put_u32(head, static_cast<uint32_t>(total));
    put_u32(head, static_cast<uint32_t>(text.size() + jpad));
    put_u32(head, 0x4E4F534A);  // "JSON"
    head += text;
    head.append(jpad, ' ');
    put_u32(head, static_cast<uint32_t>(L.end + bpad));
    put_u32(head, 0x004E4942);  // "BIN\0"
    const off_t base = static_cast<off_t>(head.size());

    std::FILE* out = std::fopen(tmp.c_str(), "wb");
    if (!out) fail(Errc::io, path + ": cannot open for writing (" + io_reason() + ")");
    bool ok = true;
    int err = 0;  // errno of the first failure
    auto note = [&](bool good) {
      if (ok && !good) err = errno;
      ok = ok && good;
    };
    auto put = [&](off_t at, const void* p, size_t n) {
      if (ok) note(::fseeko(out, at, SEEK_SET) == 0 && std::fwrite(p, 1, n, out) == n);
    };
    const auto& body = model.buffers[0].data;
    put(0, head.data(), head.size());
    put(base, body.data(), body.size());
    // The animation: times, then the spool's records scattered block by block.
    const size_t B = std::max<size_t>(1, (size_t{1} << 18) / record);
    std::vector<unsigned char> blk(B * record), col(16 * B);
    for (size_t f0 = 0; ok && f0 < F; f0 += B) {
      const size_t b = std::min(B, F - f0);
      for (size_t i = 0; i < b; ++i) {
        const float t = glb::frame_time(f0 + i, opt.fps);
        std::memcpy(&col[4 * i], &t, 4);
      }
      put(base + static_cast<off_t>(L.times + 4 * f0), col.data(), 4 * b);
    }
    if (ok) note(std::fflush(spool) == 0 && std::fseek(spool, 0, SEEK_SET) == 0);
    for (size_t f0 = 0; ok && f0 < F; f0 += B) {
      const size_t b = std::min(B, F - f0);
      note(std::fread(blk.data(), record, b, spool) == b);
      for (size_t k = 0; ok && k < static_cast<size_t>(nj); ++k) {
        for (size_t i = 0; i < b; ++i) std::memcpy(&col[16 * i], &blk[record * i + 16 * k], 16);
        put(base + static_cast<off_t>(L.rotations + 16 * (F * k + f0)), col.data(), 16 * b);
      }
      for (size_t i = 0; i < b; ++i) {
        double t[3];
        float r[3];
        std::memcpy(t, &blk[record * i + 16 * static_cast<size_t>(nj)], sizeof t);
        samples.root(J0, t, r);
        std::memcpy(&col[12 * i], r, 12);
      }
      put(base + static_cast<off_t>(L.root + 12 * f0), col.data(), 12 * b);
    }
    const unsigned char zeros[4] = {0, 0, 0, 0};
    if (bpad) put(base + static_cast<off_t>(L.end), zeros, bpad);
    note(std::fclose(out) == 0);
    if (!ok) fail(Errc::io, path + ": cannot write (" + std::string(err ? std::strerror(err) : "short write") + ")");
  }
};

GlbStreamWriter::GlbStreamWriter(std::string path, int num_joints, const GlbOptions& options)
    : impl_(std::make_unique<Impl>(std::move(path), num_joints, options)) {}

GlbStreamWriter::~GlbStreamWriter() = default;

void GlbStreamWriter::add(const double* poses, const double* trans, int64_t n) {
  Impl& m = *impl_;
  if (m.finished) fail(Errc::inval, m.path + ": the writer is finished");
  if (m.broken) fail(Errc::io, m.path + ": an earlier write failed");
  if (n < 0) fail(Errc::inval, "the frame count must not be negative");
  if (n == 0) return;
  if (!poses || !trans) fail(Errc::inval, "poses and trans must not be NULL");
  const size_t nj = static_cast<size_t>(m.samples.joints()), N = static_cast<size_t>(n);
  glb::check_finite(poses, 3 * nj * N, "poses");
  glb::check_finite(trans, 3 * N, "trans");
  // The animation alone (times, rotations, root) must fit the GLB's 4 GiB; said
  // now rather than at the end.
  if ((static_cast<uint64_t>(frames_) + N) * (16 * nj + 16) > kGlbMax)
    fail(Errc::inval, m.path + ": the take is too long for one .glb (4 GiB)");
  std::vector<float> q(4 * nj);
  for (size_t f = 0; f < N; ++f) {
    m.samples.rotations(poses + 3 * nj * f, q.data());
    std::memcpy(m.rec.data(), q.data(), 16 * nj);
    std::memcpy(m.rec.data() + 16 * nj, trans + 3 * f, 3 * sizeof(double));
    if (std::fwrite(m.rec.data(), m.record, 1, m.spool) != 1) {
      m.broken = true;
      fail(Errc::io, m.path + ": cannot write the spool file (" + io_reason() + ")");
    }
    ++frames_;
  }
}

void GlbStreamWriter::finish(const SkinData& skin) {
  Impl& m = *impl_;
  if (m.finished) fail(Errc::inval, m.path + ": the writer is already finished");
  if (m.broken) fail(Errc::io, m.path + ": an earlier write failed");
  if (frames_ < 1) fail(Errc::inval, "a take needs at least one frame");
  if (skin.num_joints != m.samples.joints())
    fail(Errc::inval, "the skin has " + std::to_string(skin.num_joints) + " joints, the frames " +
                          std::to_string(m.samples.joints()));
  m.model = tinygltf::Model();
  glb::add_body(m.model, skin, m.opt);  // checks the skin; the writer stays usable if it throws
  try {
    write_atomically(m.path, [&](const std::string& tmp) {
      m.write_file(tmp, static_cast<size_t>(frames_), skin.rest_joints);
    });
  } catch (...) {
    m.broken = true;  // the model has its animation now: no second try
    throw;
  }
  m.finished = true;
  std::fclose(m.spool);
  m.spool = nullptr;
}

}  // namespace mvfit::io
