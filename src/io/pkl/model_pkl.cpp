// .pkl model files (model_pkl.hpp): the pickle's dict of arrays -> .npy members
// -> the .npz reader's model checks.
#include "io/pkl/model_pkl.hpp"

#include <cmath>
#include <cstring>
#include <fstream>

#include "io/npz/npy.hpp"
#include "io/npz/npz.hpp"
#include "io/pkl/pickle.hpp"

namespace mvfit::io {
namespace {

using pkl::Kind;
using pkl::Pickle;
using pkl::Value;

// Larger than any official file (SMPL-X's is ~0.5 GB): refuse before reading.
constexpr uint64_t kMaxFileBytes = uint64_t(4) << 30;

class Converter {
 public:
  explicit Converter(const Pickle& p) : p_(p) {}

  // The array a model key holds, as a whole .npy.
  std::string npy_of(const Value& v, const std::string& key, int64_t n_vertices, int depth = 0) const {
    if (depth > 4) bad(key, "chumpy Ch objects nested too deep");
    if (v.kind == Kind::ndarray) {
      if (!v.built) bad(key, "a numpy array without its state (no BUILD)");
      const pkl::ArrayInfo& a = p_.array(v);
      if (a.objects) bad(key, "a numpy array of Python objects, not of numbers or strings");
      const std::string_view data = p_.bytes(v);
      return npy::header(a.descr, a.fortran, a.shape).append(data.data(), data.size());
    }
    if (v.kind == Kind::object && v.built && v.cls == pkl::Global::chumpy_ch) {
      const Value* x = p_.get(state(v), "x");
      if (!x) fail(Errc::missing, where(key) + "a chumpy Ch without its array 'x'");
      return npy_of(*x, key, n_vertices, depth + 1);
    }
    if (v.kind == Kind::object && v.built && v.cls == pkl::Global::scipy_csc) {
      if (key != "J_regressor") bad(key, "a scipy csc_matrix (only J_regressor may be sparse)");
      return dense(state(v), key, n_vertices);
    }
    bad(key, std::string("a ") + Pickle::kind_name(v) + (v.kind == Kind::object ? " without state" : "") +
                 ", not a numpy array, chumpy Ch or scipy csc_matrix");
  }

 private:
  [[noreturn]] void bad(const std::string& key, const std::string& what) const {
    fail(Errc::shape, where(key) + what);
  }
  std::string where(const std::string& key) const { return "'" + p_.name() + "': key '" + key + "' is "; }
  const Value& state(const Value& obj) const { return p_.at(obj.items.at(0)); }

 public:
  // npy::parse, its errors naming the file.
  npy::Parsed parse(std::string_view bytes, const std::string& key) const {
    try {
      return npy::parse(bytes, key);
    } catch (const Error& e) {
      fail(e.code(), "'" + p_.name() + "': " + e.what());
    }
  }

 private:

  // A 1-D numeric member of a csc_matrix's state, as doubles.
  std::vector<double> vector_of(const Value& st, const char* member, const std::string& key) const {
    const Value* v = p_.get(st, member);
    if (!v || v->kind != Kind::ndarray)
      fail(Errc::missing, where(key) + "a scipy csc_matrix without its numpy array '" + member + "'");
    const std::string bytes = npy_of(*v, key, 0);
    const npy::Parsed parsed = parse(bytes, key + "." + member);
    if (parsed.text || parsed.shape.size() != 1)
      bad(key, std::string("a scipy csc_matrix whose '") + member + "' is not a 1-D numeric array");
    std::vector<double> out(parsed.count);
    npy::to_doubles(parsed, out.data());
    return out;
  }

  // scipy's csc_matrix state -> a dense (J, N) float64 .npy (duplicates summed,
  // as scipy's todense does). Its size is bounded by the model's N (from
  // v_template, whose data is in the file) and kMaxJoints, never by _shape alone.
  std::string dense(const Value& st, const std::string& key, int64_t n_vertices) const {
    const Value* shape = p_.get(st, "_shape");
    if (!shape) shape = p_.get(st, "shape");
    if (!shape || shape->kind != Kind::tuple || shape->items.size() != 2 ||
        p_.at(shape->items[0]).kind != Kind::integer || p_.at(shape->items[1]).kind != Kind::integer)
      fail(Errc::missing, where(key) + "a scipy csc_matrix without its (rows, cols) shape");
    const int64_t rows = p_.at(shape->items[0]).i, cols = p_.at(shape->items[1]).i;
    if (rows < 1 || rows > kMaxJoints || cols != n_vertices)
      fail(Errc::shape, where(key) + "a scipy csc_matrix of shape " + npy::shape_str({rows, cols}) +
                            ", expected (J, N) = (J, " + std::to_string(n_vertices) +
                            ") with N from v_template and 1 <= J <= " + std::to_string(kMaxJoints));
    const std::vector<double> data = vector_of(st, "data", key);
    const std::vector<double> indices = vector_of(st, "indices", key);
    const std::vector<double> indptr = vector_of(st, "indptr", key);
    if (indptr.size() != size_t(cols) + 1 || indptr[0] != 0 || indptr.back() != double(data.size()) ||
        indices.size() != data.size())
      bad(key, "a scipy csc_matrix whose indptr / indices / data do not agree");
    for (size_t c = 1; c < indptr.size(); ++c)  // so 0 <= indptr[c] <= nnz, integers
      if (!(indptr[c] >= indptr[c - 1] && indptr[c] <= indptr.back()) || indptr[c] != std::floor(indptr[c]))
        bad(key, "a scipy csc_matrix whose indptr is not a non-decreasing run of integers (column " +
                     std::to_string(c - 1) + ")");
    std::vector<double> m(size_t(rows * cols), 0.0);
    for (int64_t c = 0; c < cols; ++c) {
      for (size_t k = size_t(indptr[size_t(c)]); k < size_t(indptr[size_t(c + 1)]); ++k) {
        const double r = indices[k];
        if (!(r >= 0 && r < double(rows)) || r != std::floor(r))
          bad(key, "a scipy csc_matrix with row index " + std::to_string(r) + " outside 0.." +
                       std::to_string(rows - 1));
        m[size_t(int64_t(r) * cols + c)] += data[k];
      }
    }
    const uint16_t one = 1;
    uint8_t little = 0;
    std::memcpy(&little, &one, 1);
    std::string out = npy::header(little ? "<f8" : ">f8", false, {rows, cols});
    out.append(reinterpret_cast<const char*>(m.data()), m.size() * sizeof(double));
    return out;
  }

  const Pickle& p_;
};

Model model_of(const Pickle& p) {
  const Value& root = p.root();
  if (root.kind != Kind::dict)
    fail(Errc::format, "'" + p.name() + "': the pickle holds a " + Pickle::kind_name(root) +
                           ", not a dict of model arrays");
  Converter conv(p);
  NpzMembers members;
  // v_template first: its N bounds the sparse J_regressor's dense size.
  int64_t n = 0;
  if (const Value* vt = p.get(root, "v_template")) {
    members.owned["v_template"] = conv.npy_of(*vt, "v_template", 0);
    const npy::Parsed parsed = conv.parse(members.owned["v_template"], "v_template");
    if (parsed.shape.size() == 2) n = parsed.shape[0];
  }
  for (const std::string& key : model_keys()) {
    const Value* v = p.get(root, key);
    if (!v || members.has(key)) continue;
    // A J_regressor whose N cannot be known is left out: the reader then reports
    // v_template, which it checks first.
    if (key == "J_regressor" && n == 0 && v->kind == Kind::object) continue;
    members.owned[key] = conv.npy_of(*v, key, n);
  }
  return load_model_members(std::move(members), p.name());
}

std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".pkl") == 0) name.resize(name.size() - 4);
  return name;
}

}  // namespace

bool is_pickle_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char c = 0;
  return f && f.get(c) && uint8_t(c) == 0x80;
}

Model load_model_pkl(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) fail(Errc::io, "'" + path + "': cannot open: " + std::strerror(errno));
  const std::streamoff size = f.tellg();
  if (size < 0) fail(Errc::io, "'" + path + "': cannot read its size");
  if (uint64_t(size) > kMaxFileBytes)
    fail(Errc::format, "'" + path + "': " + std::to_string(size) + " bytes, larger than any model file");
  std::string bytes(size_t(size), '\0');
  f.seekg(0);
  if (!f.read(bytes.data(), size)) fail(Errc::io, "'" + path + "': read error");
  Model m = model_of(Pickle(bytes, path));
  m.name = base_name(path);
  return m;
}

Model load_model_pkl_buffer(const void* data, size_t size, const std::string& name) {
  if (!data) fail(Errc::inval, "'" + name + "': no data");
  Model m = model_of(Pickle(std::string_view(static_cast<const char*>(data), size), name));
  m.name = name;
  return m;
}

}  // namespace mvfit::io
