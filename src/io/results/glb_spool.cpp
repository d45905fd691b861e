#include "io/results/glb_spool.hpp"

#include <cerrno>
#include <cstring>
#include <sstream>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"

namespace mvfit::io::glb {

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

// The JSON chunk's text (before its padding).
std::string json_text(tinygltf::Model& m, size_t end, const std::string& path) {
  std::vector<unsigned char> body;
  body.swap(m.buffers[0].data);  // serialized without data: byteLength 0, no BIN chunk
  std::ostringstream os;
  tinygltf::TinyGLTF w;
  const bool ok = w.WriteGltfSceneToStream(&m, os, false, true);
  body.swap(m.buffers[0].data);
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
  text.replace(at, empty.size(), "\"buffers\":[{\"byteLength\":" + std::to_string(end) + "}]");
  return text;
}

}  // namespace

GlbFile::GlbFile(const std::string& tmp, const std::string& path) : path_(path) {
  f_ = std::fopen(tmp.c_str(), "wb");
  if (!f_) fail(Errc::io, path + ": cannot open for writing (" + io_reason() + ")");
}

GlbFile::~GlbFile() {
  if (f_) std::fclose(f_);
}

void GlbFile::note(bool good) {
  if (ok_ && !good) err_ = errno;
  ok_ = ok_ && good;
}

void GlbFile::put(off_t at, const void* p, size_t n) {
  if (ok_) note(::fseeko(f_, at, SEEK_SET) == 0 && std::fwrite(p, 1, n, f_) == n);
}

void GlbFile::close() {
  note(std::fclose(f_) == 0);
  f_ = nullptr;
  if (!ok_) fail(Errc::io, path_ + ": cannot write (" + std::string(err_ ? std::strerror(err_) : "short write") + ")");
}

TrackSpool::TrackSpool(const std::string& path, int nj, const GlbOptions& opt) : path_(path), samples_(nj, opt) {
  if (opt.num_expression < 0) fail(Errc::inval, "the expression count must not be negative");
  num_expression_ = static_cast<size_t>(opt.num_expression);
  record_ = 16 * static_cast<size_t>(nj) + 3 * sizeof(double) + 4 * num_expression_;
  rec_.resize(record_);
  spool_ = spool_beside(path);
}

TrackSpool::~TrackSpool() {
  if (spool_) std::fclose(spool_);
}

void TrackSpool::add(const double* pose, const double* trans, const double* expression) {
  const size_t nj = static_cast<size_t>(samples_.joints());
  // Per frame: 4J float quaternions, then the 3 double translations (the root's
  // track needs the shape's rest root joint, known at the end), then E float weights.
  std::vector<float> q(4 * nj + num_expression_, 0.f);
  samples_.rotations(pose, q.data());
  for (size_t e = 0; expression && e < num_expression_; ++e) q[4 * nj + e] = static_cast<float>(expression[e]);
  std::memcpy(rec_.data(), q.data(), 16 * nj);
  std::memcpy(rec_.data() + 16 * nj, trans, 3 * sizeof(double));
  std::memcpy(rec_.data() + 16 * nj + 3 * sizeof(double), q.data() + 4 * nj, 4 * num_expression_);
  if (std::fwrite(rec_.data(), record_, 1, spool_) != 1)
    fail(Errc::io, path_ + ": cannot write the spool file (" + io_reason() + ")");
  ++frames_;
}

void TrackSpool::copy(GlbFile& out, off_t base, const TrackLayout& L, const double* J0,
                      const std::function<float(size_t)>& time_of) {
  const size_t F = frames_, nj = static_cast<size_t>(samples_.joints());
  // Rotations are stored joint by joint, so each block of spooled frames is
  // scattered to J places.
  const size_t B = std::max<size_t>(1, (size_t{1} << 18) / record_), E = num_expression_;
  std::vector<unsigned char> blk(B * record_), col(std::max<size_t>(16, 4 * E) * B);
  for (size_t f0 = 0; out.ok() && f0 < F; f0 += B) {
    const size_t b = std::min(B, F - f0);
    for (size_t i = 0; i < b; ++i) {
      const float t = time_of(f0 + i);
      std::memcpy(&col[4 * i], &t, 4);
    }
    out.put(base + static_cast<off_t>(L.times + 4 * f0), col.data(), 4 * b);
  }
  if (out.ok()) out.note(std::fflush(spool_) == 0 && std::fseek(spool_, 0, SEEK_SET) == 0);
  for (size_t f0 = 0; out.ok() && f0 < F; f0 += B) {
    const size_t b = std::min(B, F - f0);
    out.note(std::fread(blk.data(), record_, b, spool_) == b);
    for (size_t k = 0; out.ok() && k < nj; ++k) {
      for (size_t i = 0; i < b; ++i) std::memcpy(&col[16 * i], &blk[record_ * i + 16 * k], 16);
      out.put(base + static_cast<off_t>(L.rotations + 16 * (F * k + f0)), col.data(), 16 * b);
    }
    for (size_t i = 0; i < b; ++i) {
      double t[3];
      float r[3];
      std::memcpy(t, &blk[record_ * i + 16 * nj], sizeof t);
      samples_.root(J0, t, r);
      std::memcpy(&col[12 * i], r, 12);
    }
    out.put(base + static_cast<off_t>(L.root + 12 * f0), col.data(), 12 * b);
    if (E == 0) continue;
    for (size_t i = 0; i < b; ++i) std::memcpy(&col[4 * E * i], &blk[record_ * i + 16 * nj + 3 * sizeof(double)], 4 * E);
    out.put(base + static_cast<off_t>(L.weights + 4 * E * f0), col.data(), 4 * E * b);
  }
}

std::string glb_head(tinygltf::Model& m, size_t end, const std::string& path) {
  const std::string text = json_text(m, end, path);
  const size_t jpad = (4 - text.size() % 4) % 4, bpad = (4 - end % 4) % 4;
  const uint64_t total = 12 + 8 + text.size() + jpad + 8 + end + bpad;
  if (total > kGlbMax) fail(Errc::inval, path + ": the take is too long for one .glb (4 GiB)");
  std::string head = "glTF";
  put_u32(head, 2);
  put_u32(head, static_cast<uint32_t>(total));
  put_u32(head, static_cast<uint32_t>(text.size() + jpad));
  put_u32(head, 0x4E4F534A);  // "JSON"
  head += text;
  head.append(jpad, ' ');
  put_u32(head, static_cast<uint32_t>(end + bpad));
  put_u32(head, 0x004E4942);  // "BIN\0"
  return head;
}

}  // namespace mvfit::io::glb
