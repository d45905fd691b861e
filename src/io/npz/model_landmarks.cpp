// Triangle landmarks of model files (see model_landmarks.hpp).
#include "io/npz/model_landmarks.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "core/common/error.hpp"

namespace mvfit::io {
namespace {

constexpr int64_t kStatic = 51;   // iBUG points 17..67: brows, nose, eyes, mouth
constexpr int64_t kContour = 17;  // iBUG points 0..16: the jaw line

std::string shape_text(const std::vector<int64_t>& s) {
  std::string t = "(";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + (s.size() == 1 ? ",)" : ")");
}

[[noreturn]] void bad(const std::string& path, const std::string& key, const std::string& what) {
  fail(Errc::shape, "'" + path + "': key '" + key + "' " + what);
}

void need_shape(const NpyArray& x, const std::vector<int64_t>& want, const std::string& path,
                const std::string& key) {
  if (x.shape != want || !x.strings.empty())
    bad(path, key, "has shape " + shape_text(x.shape) + " (dtype '" + x.dtype + "'), expected numeric " +
                       shape_text(want));
}

int index_at(const NpyArray& x, size_t k, int64_t bound, const std::string& path, const std::string& key,
             const std::string& what) {
  const double v = x.data[k];
  if (!std::isfinite(v) || v != std::floor(v) || v < 0 || v >= double(bound)) {
    std::ostringstream o;
    o << "has " << what << " " << v << " at index " << k << ", outside 0.." << bound - 1;
    fail(Errc::inval, "'" + path + "': key '" + key + "' " + o.str());
  }
  return int(v);
}

// The triangle's vertex that stands for a landmark (landmark_vertices): the
// heaviest, the first of equals.
int heaviest(const std::array<int, 3>& tri, const std::array<double, 3>& w) {
  size_t h = 0;
  for (size_t c = 1; c < 3; ++c)
    if (w[c] > w[h]) h = c;
  return tri[h];
}

// Landmark `name` on face `face` of m with weights bary[3k..3k+2].
void add(Model& m, const std::string& name, int face, const NpyArray& bary, size_t k) {
  std::array<int, 3> tri{m.faces(face, 0), m.faces(face, 1), m.faces(face, 2)};
  std::array<double, 3> w{bary.data[3 * k], bary.data[3 * k + 1], bary.data[3 * k + 2]};
  m.landmark_names.push_back(name);
  m.landmark_vertices.push_back(heaviest(tri, w));
  m.landmark_tri.push_back(tri);
  m.landmark_bary.push_back(w);
}

// Every landmark read so far as its own vertex, so the triangle arrays cover all.
void vertex_entries(Model& m) {
  for (size_t i = m.landmark_tri.size(); i < m.landmark_vertices.size(); ++i) {
    const int v = m.landmark_vertices[i];
    m.landmark_tri.push_back({v, v, v});
    m.landmark_bary.push_back({1.0, 0.0, 0.0});
  }
}

void read_own(Model& m, const LandmarkArrays& a, const std::string& path) {
  if (!a.triangles || !a.bary)
    fail(Errc::missing, "'" + path + "': key '" + std::string(a.triangles ? "landmark_bary" : "landmark_triangles") +
                            "' is missing (landmark_triangles and landmark_bary go together)");
  const int64_t nl = m.num_landmarks();
  if (nl == 0) fail(Errc::missing, "'" + path + "': landmark_triangles without landmark_names");
  need_shape(*a.triangles, {nl, 3}, path, "landmark_triangles");
  need_shape(*a.bary, {nl, 3}, path, "landmark_bary");
  m.landmark_tri.assign(size_t(nl), {});
  m.landmark_bary.assign(size_t(nl), {});
  for (size_t i = 0; i < size_t(nl); ++i)
    for (size_t c = 0; c < 3; ++c) {
      m.landmark_tri[i][c] = index_at(*a.triangles, 3 * i + c, m.num_vertices(), path,
                                      "landmark_triangles", "vertex");
      m.landmark_bary[i][c] = a.bary->data[3 * i + c];  // finite, sum 1: validate()
    }
  for (size_t i = 0; i < size_t(nl); ++i) m.landmark_vertices[i] = heaviest(m.landmark_tri[i], m.landmark_bary[i]);
}

void read_smplx(Model& m, const LandmarkArrays& a, const std::string& path) {
  need_shape(*a.lmk_faces, {kStatic}, path, "lmk_faces_idx");
  need_shape(*a.lmk_bary, {kStatic, 3}, path, "lmk_bary_coords");
  const int64_t nf = m.num_faces();
  std::vector<int> contour;  // faces of the frontal contour, empty when the file has none
  if (a.dyn_faces || a.dyn_bary) {
    if (!a.dyn_faces || !a.dyn_bary)
      fail(Errc::missing, "'" + path + "': key '" +
                              std::string(a.dyn_faces ? "dynamic_lmk_bary_coords" : "dynamic_lmk_faces_idx") +
                              "' is missing (the dynamic contour needs both)");
    const std::vector<int64_t>& s = a.dyn_faces->shape;
    if (s.size() != 2 || s[0] < 1 || s[1] != kContour || !a.dyn_faces->strings.empty())
      bad(path, "dynamic_lmk_faces_idx", "has shape " + shape_text(s) + ", expected numeric (R, 17), R >= 1");
    need_shape(*a.dyn_bary, {s[0], kContour, 3}, path, "dynamic_lmk_bary_coords");
    for (size_t k = 0; k < size_t(kContour); ++k)
      contour.push_back(index_at(*a.dyn_faces, k, nf, path, "dynamic_lmk_faces_idx", "face"));
  }
  const std::set<std::string> have(m.landmark_names.begin(), m.landmark_names.end());
  vertex_entries(m);
  for (size_t k = 0; k < contour.size(); ++k) {
    const std::string name = "face_" + std::to_string(k);
    if (!have.count(name)) add(m, name, contour[k], *a.dyn_bary, k);
  }
  for (size_t k = 0; k < size_t(kStatic); ++k) {
    const std::string name = "face_" + std::to_string(kContour + int64_t(k));
    const int face = index_at(*a.lmk_faces, k, nf, path, "lmk_faces_idx", "face");
    if (!have.count(name)) add(m, name, face, *a.lmk_bary, k);
  }
}

}  // namespace

void read_triangle_landmarks(Model& m, const LandmarkArrays& a, const std::string& path) {
  if (a.triangles || a.bary) {
    read_own(m, a, path);
    return;
  }
  if (a.lmk_bary && !a.lmk_faces)
    fail(Errc::missing, "'" + path + "': key 'lmk_faces_idx' is missing (lmk_bary_coords needs it)");
  if (a.lmk_faces && a.lmk_bary) read_smplx(m, a, path);
}

void write_triangle_landmarks(const Model& m, std::map<std::string, NpyArray>& out) {
  if (m.landmark_tri.empty()) return;
  NpyArray t, b;
  t.shape = b.shape = {m.num_landmarks(), 3};
  t.dtype = "<i4";
  b.dtype = "<f8";
  for (size_t i = 0; i < m.landmark_tri.size(); ++i)
    for (size_t c = 0; c < 3; ++c) {
      t.data.push_back(m.landmark_tri[i][c]);
      b.data.push_back(m.landmark_bary[i][c]);
    }
  out["landmark_triangles"] = t;
  out["landmark_bary"] = b;
}

}  // namespace mvfit::io
