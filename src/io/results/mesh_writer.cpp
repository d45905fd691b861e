#include "io/results/mesh_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "core/common/error.hpp"
#include "io/results/atomic_file.hpp"

namespace mvfit::io {
namespace {

void check_mesh(const double* v, int64_t nv, const int32_t* f, int64_t nf) {
  if (nv > 0 && !v) fail(Errc::inval, "vertices must not be NULL");
  if (nf > 0 && !f) fail(Errc::inval, "faces must not be NULL");
  for (int64_t i = 0; i < 3 * nv; ++i)
    if (!std::isfinite(v[i]))
      fail(Errc::nonfinite, "vertex " + std::to_string(i / 3) + " is not finite");
  for (int64_t i = 0; i < 3 * nf; ++i)
    if (f[i] < 0 || f[i] >= nv)
      fail(Errc::inval, "face " + std::to_string(i / 3) + " refers to vertex " +
                            std::to_string(f[i]) + " of " + std::to_string(nv));
}

void write_obj(const std::string& tmp, const double* v, int64_t nv, const int32_t* f, int64_t nf) {
  std::FILE* out = std::fopen(tmp.c_str(), "w");
  if (!out) fail(Errc::io, tmp + ": cannot create");
  std::fprintf(out, "# mvfit mesh: %lld vertices, %lld faces\n", (long long)nv, (long long)nf);
  for (int64_t i = 0; i < nv; ++i)
    std::fprintf(out, "v %.6f %.6f %.6f\n", v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  for (int64_t i = 0; i < nf; ++i)
    std::fprintf(out, "f %d %d %d\n", f[3 * i] + 1, f[3 * i + 1] + 1, f[3 * i + 2] + 1);
  bool ok = !std::ferror(out);
  ok = (std::fclose(out) == 0) && ok;
  if (!ok) fail(Errc::io, tmp + ": write failed");
}

void write_ply(const std::string& tmp, const double* v, int64_t nv, const int32_t* f, int64_t nf) {
  std::ofstream out(tmp, std::ios::binary);
  if (!out) fail(Errc::io, tmp + ": cannot create");
  out << "ply\nformat binary_little_endian 1.0\ncomment mvfit mesh\n"
      << "element vertex " << nv << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << nf << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<char> buf;
  buf.reserve(static_cast<size_t>(nv * 12 + nf * 13));
  auto put = [&buf](const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    buf.insert(buf.end(), c, c + n);  // x86/ARM little endian: bytes as they are
  };
  for (int64_t i = 0; i < 3 * nv; ++i) {
    float x = static_cast<float>(v[i]);
    put(&x, 4);
  }
  for (int64_t i = 0; i < nf; ++i) {
    unsigned char three = 3;
    put(&three, 1);
    put(f + 3 * i, 12);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out.close();
  if (!out) fail(Errc::io, tmp + ": write failed");
}

}  // namespace

void write_mesh(const std::string& path, MeshFormat format, const double* vertices,
                int64_t num_vertices, const int32_t* faces, int64_t num_faces) {
  check_mesh(vertices, num_vertices, faces, num_faces);
  write_atomically(path, [&](const std::string& tmp) {
    if (format == MeshFormat::obj)
      write_obj(tmp, vertices, num_vertices, faces, num_faces);
    else
      write_ply(tmp, vertices, num_vertices, faces, num_faces);
  });
}

}  // namespace mvfit::io
