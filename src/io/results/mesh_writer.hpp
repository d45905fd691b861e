// Triangle mesh files: Wavefront OBJ (ASCII) and PLY (binary little endian).
#pragma once

#include <cstdint>
#include <string>

namespace mvfit::io {

enum class MeshFormat { obj = 0, ply = 1 };

// vertices: n x 3 row-major; faces: f x 3 0-based. Validates ids and finiteness
// (Errc::inval / nonfinite) before writing anything; atomic (atomic_file.hpp).
void write_mesh(const std::string& path, MeshFormat format, const double* vertices,
                int64_t num_vertices, const int32_t* faces, int64_t num_faces);

}  // namespace mvfit::io
