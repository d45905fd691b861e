// SMPL-format model files: key/shape checks on the npz arrays, conversion into
// mvfit::Model, and the writer. The invariants themselves live in validate().
#include <cmath>
#include <sstream>

#include "core/common/error.hpp"
#include "io/npz/model_landmarks.hpp"
#include "io/npz/npy.hpp"
#include "io/npz/npz.hpp"

namespace mvfit::io {
namespace {

// The file's members, each parsed on first use (header checked, data located,
// errors naming the file): the large float arrays are converted straight into the
// model's matrices (no intermediate copy: a model is tens of megabytes and its
// load time is mostly first touches of memory), the small ones decoded.
class Members {
 public:
  // Every member's header is checked at once (cheap: no conversion), so a
  // malformed member is reported before any missing key.
  Members(NpzMembers bytes, const std::string& path) : bytes_(std::move(bytes)), path_(path) {
    for (const auto& kv : bytes_.views) parsed(kv.first);
    for (const auto& kv : bytes_.owned) parsed(kv.first);
  }
  size_t count(const std::string& key) const { return bytes_.has(key) ? 1 : 0; }
  const npy::Parsed& parsed(const std::string& key) {
    auto it = parsed_.find(key);
    if (it != parsed_.end()) return it->second;
    return parsed_.emplace(key, wrap([&] { return npy::parse(raw(key), key); })).first->second;
  }
  const NpyArray& decoded(const std::string& key) {
    auto it = decoded_.find(key);
    if (it != decoded_.end()) return it->second;
    return decoded_.emplace(key, wrap([&] { return npy::decode(std::string(raw(key)), key); }))
        .first->second;
  }

 private:
  std::string_view raw(const std::string& key) const {
    if (!bytes_.has(key)) fail(Errc::missing, "'" + path_ + "': required key '" + key + "' is missing");
    return bytes_.get(key);
  }
  template <class F>
  auto wrap(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const Error& e) {
      if (e.code() == Errc::missing) throw;
      fail(e.code(), "'" + path_ + "': " + e.what());
    }
  }
  NpzMembers bytes_;
  std::map<std::string, npy::Parsed> parsed_;
  std::map<std::string, NpyArray> decoded_;
  std::string path_;
};

// smplx's vertex ids for SMPL topology (design.md section 3), used when a
// 6890-vertex file carries no landmark keys.
constexpr int kSmplVertices = 6890;
const char* const kSmplLandmarkNames[] = {
    "nose",         "right_eye",      "left_eye",   "right_ear",
    "left_ear",     "left_big_toe",   "left_small_toe", "left_heel",
    "right_big_toe", "right_small_toe", "right_heel"};
const int kSmplLandmarkVertices[] = {332, 6260, 2800, 4071, 583, 3216, 3226, 3387, 6617, 6624, 6787};

// A numeric member, parsed (a missing key or a string dtype is an error).
const npy::Parsed& numeric(Members& a, const std::string& key, const std::string& path) {
  const npy::Parsed& x = a.parsed(key);
  if (x.text)
    fail(Errc::shape, "'" + path + "': key '" + key + "' has non-numeric dtype '" + x.dtype + "'");
  return x;
}

const NpyArray& numeric_decoded(Members& a, const std::string& key, const std::string& path) {
  numeric(a, key, path);
  return a.decoded(key);
}

[[noreturn]] void bad_shape(const std::string& path, const std::string& key,
                            const std::string& expected, const std::vector<int64_t>& shape) {
  fail(Errc::shape, "'" + path + "': key '" + key + "' must have shape " + expected + ", got " +
                        npy::shape_str(shape));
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
void copy_into(M& m, const npy::Parsed& x, Eigen::Index rows, Eigen::Index cols) {
  m.resize(rows, cols);  // the caller checked that x has rows * cols values
  npy::to_doubles(x, m.data());
}

const std::vector<std::string> kModelKeysList{"v_template", "shapedirs", "posedirs", "J_regressor",
                                          "weights", "kintree_table", "f", "landmark_names",
                                          "landmark_vertices", "joint_names",
                                          "lmk_faces_idx", "exprdirs",  // lmk_faces_idx marks SMPL-X files
                                          "lmk_bary_coords", "dynamic_lmk_faces_idx",
                                          "dynamic_lmk_bary_coords", "landmark_triangles",
                                          "landmark_bary"};

// A 1-D string member (landmark_names, joint_names).
const NpyArray& string_array(Members& a, const std::string& key, const std::string& path) {
  const NpyArray& x = a.decoded(key);
  if (x.strings.size() != size_t(x.size()) || (x.size() > 0 && x.strings.empty()) || !x.data.empty())
    fail(Errc::shape, "'" + path + "': key '" + key + "' must be a string array, got dtype '" +
                          x.dtype + "'");
  if (x.shape.size() != 1) bad_shape(path, key, "(L,)", x.shape);
  return x;
}

// posedirs in the file -> Model::posedirs; empty when absent or all zero (no pose
// correctives: nothing to store or evaluate).
void read_posedirs(Members& a, const std::string& path, int64_t n, int64_t nf, Model& m) {
  if (!a.count("posedirs")) return;
  const npy::Parsed& pd = numeric(a, "posedirs", path);
  // (N, 3, 9(J-1)) as smplx stores it (207 for SMPL); (3N, 9(J-1)) is the same
  // bytes; (9(J-1), 3N) is smplx's internal transposed form, accepted because it
  // costs one transpose.
  const std::vector<int64_t> pd_a{n, 3, nf}, pd_b{3 * n, nf}, pd_c{nf, 3 * n};
  if (pd.shape != pd_a && pd.shape != pd_b && pd.shape != pd_c)
    bad_shape(path, "posedirs", "(N, 3, 9(J-1)) = (" + std::to_string(n) + ", 3, " +
                                    std::to_string(nf) + ")", pd.shape);
  if (pd.shape == pd_c) {
    MatX t;
    copy_into(t, pd, nf, 3 * n);
    m.posedirs = t.transpose();
  } else {
    copy_into(m.posedirs, pd, 3 * n, nf);
  }
  // Any NaN/Inf must reach validate(), so only exact zeros count as "none".
  if ((m.posedirs.array() == 0.0).all()) m.posedirs.resize(0, 0);
}

// Builds and validates the model from the arrays of `path` (a file or a name).
Model model_from_members(Members& a, const std::string& path) {
  // Presence first, in a fixed order, so the message names the first absent key.
  for (const char* k : {"v_template", "shapedirs", "J_regressor", "weights", "kintree_table", "f"})
    if (!a.count(k)) fail(Errc::missing, "'" + path + "': required key '" + k + "' is missing");

  Model m;
  const npy::Parsed& vt = numeric(a, "v_template", path);
  if (vt.shape.size() != 2 || vt.shape[1] != 3 || vt.shape[0] < 1)
    bad_shape(path, "v_template", "(N, 3) with N >= 1", vt.shape);
  const int64_t n = vt.shape[0];
  const std::string ns = std::to_string(n);
  copy_into(m.v_template, vt, n, 3);

  const npy::Parsed& sd = numeric(a, "shapedirs", path);
  if (sd.shape.size() != 3 || sd.shape[0] != n || sd.shape[1] != 3)
    bad_shape(path, "shapedirs", "(N, 3, B) = (" + ns + ", 3, B)", sd.shape);
  copy_into(m.shapedirs, sd, 3 * n, sd.shape[2]);

  // The tree fixes J (smplx: parents = kintree_table[0]); every joint-sized key follows it.
  const NpyArray& kt = numeric_decoded(a, "kintree_table", path);
  if (kt.shape.size() != 2 || kt.shape[0] != 2 || kt.shape[1] < 1 || kt.shape[1] > kMaxJoints)
    bad_shape(path, "kintree_table", "(2, J) with 1 <= J <= " + std::to_string(kMaxJoints), kt.shape);
  const int nj = int(kt.shape[1]);
  const std::string js = std::to_string(nj);
  m.parents.assign(size_t(nj), -1);
  for (int k = 1; k < nj; ++k) {
    const double v = kt.data[size_t(k)];
    const int p = to_index(v, path, "kintree_table", size_t(k));
    if (p < -1 || p >= nj) {  // -1 (a second root) is left to validate()
      std::ostringstream s;
      s.precision(0);
      s << std::fixed << "'" << path << "': kintree_table: joint " << k
        << " has out-of-range parent " << v << " (valid: 0.." << nj - 1 << ")";
      fail(Errc::tree, s.str());
    }
    m.parents[size_t(k)] = p;
  }
  // parents[0] is forced to -1 whatever the file holds (SMPL stores 2^32-1).

  const npy::Parsed& jr = numeric(a, "J_regressor", path);
  if (jr.shape != std::vector<int64_t>{nj, n})
    bad_shape(path, "J_regressor", "(J, N) = (" + js + ", " + ns + ") (J from kintree_table)", jr.shape);
  copy_into(m.j_regressor, jr, nj, n);

  const npy::Parsed& w = numeric(a, "weights", path);
  if (w.shape != std::vector<int64_t>{n, nj})
    bad_shape(path, "weights", "(N, J) = (" + ns + ", " + js + ") (J from kintree_table)", w.shape);
  copy_into(m.weights, w, n, nj);

  read_posedirs(a, path, n, 9 * int64_t(nj - 1), m);

  // SMPL-X's shapedirs hold the shape directions, then the expression ones
  // (smplx: 300 + 100, or v1.0's 10 + 10), split as smplx splits them: the
  // shape part is the shape, the rest the expression directions. A 55-joint
  // file with SMPL-X's landmark embedding is SMPL-X; any other file's columns
  // are all shape. mvfit's own files (save_model_npz) carry them as `exprdirs`.
  if (nj == 55 && a.count("lmk_faces_idx")) {
    const Eigen::Index cols = m.shapedirs.cols();
    const Eigen::Index shape = cols >= 400 ? 300 : cols == 20 ? 10 : cols;
    if (shape < cols) {
      m.exprdirs = MatX(m.shapedirs.rightCols(cols - shape));
      m.shapedirs = MatX(m.shapedirs.leftCols(shape));
    }
  }
  if (a.count("exprdirs")) {
    const npy::Parsed& ed = numeric(a, "exprdirs", path);
    if (ed.shape.size() != 3 || ed.shape[0] != n || ed.shape[1] != 3)
      bad_shape(path, "exprdirs", "(N, 3, E) = (" + ns + ", 3, E)", ed.shape);
    copy_into(m.exprdirs, ed, 3 * n, ed.shape[2]);
  }

  if (a.count("joint_names")) {
    const NpyArray& jn = string_array(a, "joint_names", path);
    if (jn.shape[0] != nj) bad_shape(path, "joint_names", "(J,) = (" + js + ",)", jn.shape);
    m.joint_names = jn.strings;
  }

  const NpyArray& f = numeric_decoded(a, "f", path);
  if (f.shape.size() != 2 || f.shape[1] != 3) bad_shape(path, "f", "(F, 3)", f.shape);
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
    const NpyArray& ln = string_array(a, "landmark_names", path);
    const NpyArray& lv = numeric_decoded(a, "landmark_vertices", path);
    if (lv.shape != std::vector<int64_t>{ln.shape[0]})
      bad_shape(path, "landmark_vertices", "(L,) = (" + std::to_string(ln.shape[0]) + ",)", lv.shape);
    m.landmark_names = ln.strings;
    for (size_t k = 0; k < lv.data.size(); ++k)
      m.landmark_vertices.push_back(to_index(lv.data[k], path, "landmark_vertices", k));
  } else if (n == kSmplVertices) {
    for (size_t k = 0; k < sizeof kSmplLandmarkVertices / sizeof(int); ++k) {
      m.landmark_names.emplace_back(kSmplLandmarkNames[k]);
      m.landmark_vertices.push_back(kSmplLandmarkVertices[k]);
    }
  }
  LandmarkArrays la;
  auto opt = [&](const char* key) { return a.count(key) ? &numeric_decoded(a, key, path) : nullptr; };
  la.triangles = opt("landmark_triangles");
  la.bary = opt("landmark_bary");
  la.lmk_faces = opt("lmk_faces_idx");
  la.lmk_bary = opt("lmk_bary_coords");
  la.dyn_faces = opt("dynamic_lmk_faces_idx");
  la.dyn_bary = opt("dynamic_lmk_bary_coords");
  read_triangle_landmarks(m, la, path);

  try {
    validate(m);
  } catch (const Error& e) {
    fail(e.code(), "'" + path + "': " + e.what());
  }
  finalize(m);
  return m;
}

}  // namespace

const std::vector<std::string>& model_keys() { return kModelKeysList; }

Model load_model_members(NpzMembers members, const std::string& name) {
  Members a(std::move(members), name);
  return model_from_members(a, name);
}

Model load_model_npz(const std::string& path) {
  Members a(read_npz_members(path, nullptr, 0, kModelKeysList), path);
  Model m = model_from_members(a, path);
  const size_t slash = path.find_last_of('/');
  m.name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (m.name.size() > 4 && m.name.compare(m.name.size() - 4, 4, ".npz") == 0)
    m.name.resize(m.name.size() - 4);
  return m;
}

Model load_model_npz_buffer(const void* data, size_t size, const std::string& name) {
  if (!data) fail(Errc::inval, "'" + name + "': no data");
  Members a(read_npz_members(name, data, size, kModelKeysList), name);
  Model m = model_from_members(a, name);
  m.name = name;
  return m;
}

void save_model_npz(const Model& model, const std::string& path) {
  validate(model);
  const int64_t n = model.num_vertices(), b = model.num_betas();
  const int nj = model.num_joints();
  const int64_t nf = model.num_pose_features();
  auto numeric_array = [](std::vector<int64_t> shape, const double* p, size_t count,
                          const char* dtype) {
    NpyArray x;
    x.shape = std::move(shape);
    x.dtype = dtype;
    x.data.assign(p, p + count);
    return x;
  };
  std::map<std::string, NpyArray> a;
  a["v_template"] = numeric_array({n, 3}, model.v_template.data(), size_t(3 * n), "<f8");
  a["shapedirs"] = numeric_array({n, 3, b}, model.shapedirs.data(), size_t(3 * n * b), "<f8");
  if (model.num_expression() > 0) {
    const int64_t e = model.num_expression();
    a["exprdirs"] = numeric_array({n, 3, e}, model.exprdirs.data(), size_t(3 * n * e), "<f8");
  }
  if (model.posedirs.size() > 0) {
    a["posedirs"] = numeric_array({n, 3, nf}, model.posedirs.data(), size_t(3 * n * nf), "<f8");
  } else {  // none: zeros for SMPL tools, which require the key (float32: half the bytes)
    NpyArray pd;
    pd.shape = {n, 3, nf};
    pd.dtype = "<f4";
    pd.all_zero = true;
    a["posedirs"] = pd;
  }
  a["J_regressor"] = numeric_array({nj, n}, model.j_regressor.data(), size_t(nj * n), "<f8");
  a["weights"] = numeric_array({n, nj}, model.weights.data(), size_t(nj * n), "<f8");

  NpyArray kt;
  kt.shape = {2, nj};
  kt.dtype = "<i4";
  for (int k = 0; k < nj; ++k) kt.data.push_back(model.parents[size_t(k)]);
  for (int k = 0; k < nj; ++k) kt.data.push_back(k);
  a["kintree_table"] = kt;

  // Names only where they are not the defaults a reader would give the count.
  if (!model.joint_names.empty() && model.joint_names != default_joint_names(nj)) {
    NpyArray jn;
    jn.shape = {nj};
    jn.dtype = "<U";
    jn.strings = model.joint_names;
    a["joint_names"] = jn;
  }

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
    write_triangle_landmarks(model, a);
  }
  write_npz(path, a);
}

}  // namespace mvfit::io
