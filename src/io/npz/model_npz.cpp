// SMPL-format model files: key/shape checks on the npz arrays, conversion into
// mvfit::Model, and the writer. The invariants themselves live in validate().
#include <cmath>
#include <sstream>

#include "core/common/error.hpp"
#include "io/npz/npy.hpp"
#include "io/npz/npz.hpp"

namespace mvfit::io {
namespace {

using Arrays = std::map<std::string, NpyArray>;

// smplx's vertex ids for SMPL topology (design.md section 3), used when a
// 6890-vertex file carries no landmark keys.
constexpr int kSmplVertices = 6890;
const char* const kSmplLandmarkNames[] = {
    "nose",         "right_eye",      "left_eye",   "right_ear",
    "left_ear",     "left_big_toe",   "left_small_toe", "left_heel",
    "right_big_toe", "right_small_toe", "right_heel"};
const int kSmplLandmarkVertices[] = {332, 6260, 2800, 4071, 583, 3216, 3226, 3387, 6617, 6624, 6787};

const NpyArray& get(const Arrays& a, const std::string& key, const std::string& path) {
  auto it = a.find(key);
  if (it == a.end()) fail(Errc::missing, "'" + path + "': required key '" + key + "' is missing");
  return it->second;
}

const NpyArray& numeric(const Arrays& a, const std::string& key, const std::string& path) {
  const NpyArray& x = get(a, key, path);
  if (!x.strings.empty() || x.data.size() != size_t(x.size()))
    fail(Errc::shape, "'" + path + "': key '" + key + "' has non-numeric dtype '" + x.dtype + "'");
  return x;
}

[[noreturn]] void bad_shape(const std::string& path, const std::string& key,
                            const std::string& expected, const NpyArray& x) {
  fail(Errc::shape, "'" + path + "': key '" + key + "' must have shape " + expected + ", got " +
                        npy::shape_str(x.shape));
}

// Integer conversion of an index-valued array (faces, kintree, landmark ids).
int to_index(double v, const std::string& path, const std::string& key, size_t k) {
  if (!std::isfinite(v))
    fail(Errc::nonfinite, "'" + path + "': key '" + key + "' has a non-finite value at index " +
                              std::to_string(k));
  if (v != std::floor(v))
    fail(Errc::shape, "'" + path + "': key '" + key + "' must hold integers, got " +
                          std::to_string(v) + " at index " + std::to_string(k));
  if (v < -2147483648.0 || v > 2147483647.0) return -2;  // out of range for any use
  return int(v);
}

template <class M>
void copy_into(M& m, const NpyArray& x, Eigen::Index rows, Eigen::Index cols) {
  m.resize(rows, cols);
  for (Eigen::Index k = 0; k < rows * cols; ++k) m.data()[k] = x.data[size_t(k)];
}

}  // namespace

Model load_model_npz(const std::string& path) {
  const Arrays a = read_npz(path, {"v_template", "shapedirs", "posedirs", "J_regressor", "weights",
                                   "kintree_table", "f", "landmark_names", "landmark_vertices"});
  // Presence first, in a fixed order, so the message names the first absent key.
  for (const char* k : {"v_template", "shapedirs", "posedirs", "J_regressor", "weights",
                        "kintree_table", "f"})
    get(a, k, path);

  Model m;
  const NpyArray& vt = numeric(a, "v_template", path);
  if (vt.shape.size() != 2 || vt.shape[1] != 3 || vt.shape[0] < 1)
    bad_shape(path, "v_template", "(N, 3) with N >= 1", vt);
  const int64_t n = vt.shape[0];
  const std::string ns = std::to_string(n);
  copy_into(m.v_template, vt, n, 3);

  const NpyArray& sd = numeric(a, "shapedirs", path);
  if (sd.shape.size() != 3 || sd.shape[0] != n || sd.shape[1] != 3)
    bad_shape(path, "shapedirs", "(N, 3, B) = (" + ns + ", 3, B)", sd);
  copy_into(m.shapedirs, sd, 3 * n, sd.shape[2]);

  // (N, 3, 207) as smplx stores it; (3N, 207) is the same bytes; (207, 3N) is
  // smplx's internal transposed form, accepted because it costs one transpose.
  const NpyArray& pd = numeric(a, "posedirs", path);
  const std::vector<int64_t> pd_a{n, 3, kNumPoseFeatures}, pd_b{3 * n, kNumPoseFeatures},
      pd_c{kNumPoseFeatures, 3 * n};
  if (pd.shape == pd_a || pd.shape == pd_b) {
    copy_into(m.posedirs, pd, 3 * n, kNumPoseFeatures);
  } else if (pd.shape == pd_c) {
    m.posedirs.resize(3 * n, kNumPoseFeatures);
    for (int64_t p = 0; p < kNumPoseFeatures; ++p)
      for (int64_t r = 0; r < 3 * n; ++r) m.posedirs(r, p) = pd.data[size_t(p * 3 * n + r)];
  } else {
    bad_shape(path, "posedirs", "(N, 3, 207) = (" + ns + ", 3, 207)", pd);
  }

  const NpyArray& jr = numeric(a, "J_regressor", path);
  if (jr.shape != std::vector<int64_t>{kNumJoints, n})
    bad_shape(path, "J_regressor", "(24, N) = (24, " + ns + ")", jr);
  copy_into(m.j_regressor, jr, kNumJoints, n);

  const NpyArray& w = numeric(a, "weights", path);
  if (w.shape != std::vector<int64_t>{n, kNumJoints})
    bad_shape(path, "weights", "(N, 24) = (" + ns + ", 24)", w);
  copy_into(m.weights, w, n, kNumJoints);

  const NpyArray& kt = numeric(a, "kintree_table", path);
  if (kt.shape != std::vector<int64_t>{2, kNumJoints}) bad_shape(path, "kintree_table", "(2, 24)", kt);
  m.parents.assign(kNumJoints, -1);
  for (int k = 1; k < kNumJoints; ++k) {
    const double v = kt.data[size_t(k)];
    const int p = to_index(v, path, "kintree_table", size_t(k));
    if (p < -1 || p >= kNumJoints) {  // -1 (a second root) is left to validate()
      std::ostringstream s;
      s.precision(0);
      s << std::fixed << "'" << path << "': kintree_table: joint " << k
        << " has out-of-range parent " << v << " (valid: 0..23)";
      fail(Errc::tree, s.str());
    }
    m.parents[size_t(k)] = p;
  }
  // parents[0] is forced to -1 whatever the file holds (SMPL stores 2^32-1).

  const NpyArray& f = numeric(a, "f", path);
  if (f.shape.size() != 2 || f.shape[1] != 3) bad_shape(path, "f", "(F, 3)", f);
  m.faces.resize(f.shape[0], 3);
  for (size_t k = 0; k < f.data.size(); ++k) {
    const int v = to_index(f.data[k], path, "f", k);
    m.faces.data()[k] = v < 0 ? -1 : v;  // validate() names out-of-range faces
  }

  const bool has_names = a.count("landmark_names") != 0;
  const bool has_ids = a.count("landmark_vertices") != 0;
  if (has_names != has_ids)
    fail(Errc::missing, "'" + path + "': key '" +
                            std::string(has_names ? "landmark_vertices" : "landmark_names") +
                            "' is missing (landmark_names and landmark_vertices go together)");
  if (has_names) {
    const NpyArray& ln = a.at("landmark_names");
    if (ln.strings.size() != size_t(ln.size()) || (ln.size() > 0 && ln.strings.empty()) ||
        (!ln.data.empty()))
      fail(Errc::shape, "'" + path + "': key 'landmark_names' must be a string array, got dtype '" +
                            ln.dtype + "'");
    if (ln.shape.size() != 1) bad_shape(path, "landmark_names", "(L,)", ln);
    const NpyArray& lv = numeric(a, "landmark_vertices", path);
    if (lv.shape != std::vector<int64_t>{ln.shape[0]})
      bad_shape(path, "landmark_vertices", "(L,) = (" + std::to_string(ln.shape[0]) + ",)", lv);
    m.landmark_names = ln.strings;
    for (size_t k = 0; k < lv.data.size(); ++k)
      m.landmark_vertices.push_back(to_index(lv.data[k], path, "landmark_vertices", k));
  } else if (n == kSmplVertices) {
    for (size_t k = 0; k < sizeof kSmplLandmarkVertices / sizeof(int); ++k) {
      m.landmark_names.emplace_back(kSmplLandmarkNames[k]);
      m.landmark_vertices.push_back(kSmplLandmarkVertices[k]);
    }
  }

  const size_t slash = path.find_last_of('/');
  m.name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (m.name.size() > 4 && m.name.compare(m.name.size() - 4, 4, ".npz") == 0)
    m.name.resize(m.name.size() - 4);

  try {
    validate(m);
  } catch (const Error& e) {
    fail(e.code(), "'" + path + "': " + e.what());
  }
  finalize(m);
  return m;
}

void save_model_npz(const Model& model, const std::string& path) {
  validate(model);
  const int64_t n = model.num_vertices(), b = model.num_betas();
  auto numeric_array = [](std::vector<int64_t> shape, const double* p, size_t count,
                          const char* dtype) {
    NpyArray x;
    x.shape = std::move(shape);
    x.dtype = dtype;
    x.data.assign(p, p + count);
    return x;
  };
  Arrays a;
  a["v_template"] = numeric_array({n, 3}, model.v_template.data(), size_t(3 * n), "<f8");
  a["shapedirs"] = numeric_array({n, 3, b}, model.shapedirs.data(), size_t(3 * n * b), "<f8");
  a["posedirs"] = numeric_array({n, 3, kNumPoseFeatures}, model.posedirs.data(),
                                size_t(3 * n * kNumPoseFeatures), "<f8");
  a["J_regressor"] = numeric_array({kNumJoints, n}, model.j_regressor.data(),
                                   size_t(kNumJoints * n), "<f8");
  a["weights"] = numeric_array({n, kNumJoints}, model.weights.data(), size_t(kNumJoints * n), "<f8");

  NpyArray kt;
  kt.shape = {2, kNumJoints};
  kt.dtype = "<i4";
  for (int k = 0; k < kNumJoints; ++k) kt.data.push_back(model.parents[size_t(k)]);
  for (int k = 0; k < kNumJoints; ++k) kt.data.push_back(k);
  a["kintree_table"] = kt;

  NpyArray f;
  f.shape = {model.num_faces(), 3};
  f.dtype = "<i4";
  f.data.assign(model.faces.data(), model.faces.data() + model.faces.size());
  a["f"] = f;

  if (model.num_landmarks() > 0) {
    NpyArray ln;
    ln.shape = {model.num_landmarks()};
    ln.dtype = "<U";
    ln.strings = model.landmark_names;
    a["landmark_names"] = ln;
    NpyArray lv;
    lv.shape = {model.num_landmarks()};
    lv.dtype = "<i4";
    lv.data.assign(model.landmark_vertices.begin(), model.landmark_vertices.end());
    a["landmark_vertices"] = lv;
  }
  write_npz(path, a);
}

}  // namespace mvfit::io
