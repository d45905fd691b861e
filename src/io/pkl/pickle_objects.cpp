// The whitelist of the pickle reader (pickle.hpp) and what its names do: the
// globals the official model files name, and REDUCE / NEWOBJ / BUILD for exactly
// the arguments and states numpy, chumpy, scipy and Python's copyreg give them.
// Every other name or argument is an error; nothing is ever called.
#include <limits>

#include "io/npz/npy.hpp"
#include "io/pkl/pickle.hpp"

namespace mvfit::io::pkl {
namespace {

struct Allowed {
  const char* module;
  const char* name;
  Global which;
};

// Python 2 and 3 spellings; numpy 1 and 2; scipy before and after 1.8.
const Allowed kAllowed[] = {
    {"numpy.core.multiarray", "_reconstruct", Global::np_reconstruct},
    {"numpy._core.multiarray", "_reconstruct", Global::np_reconstruct},
    {"numpy", "ndarray", Global::np_ndarray},
    {"numpy", "dtype", Global::np_dtype},
    {"numpy.core.multiarray", "scalar", Global::np_scalar},
    {"numpy._core.multiarray", "scalar", Global::np_scalar},
    {"_codecs", "encode", Global::codecs_encode},
    {"copy_reg", "_reconstructor", Global::copyreg_reconstructor},
    {"copyreg", "_reconstructor", Global::copyreg_reconstructor},
    {"__builtin__", "object", Global::builtin_object},
    {"builtins", "object", Global::builtin_object},
    {"__builtin__", "set", Global::builtin_set},
    {"builtins", "set", Global::builtin_set},
    {"__builtin__", "frozenset", Global::builtin_frozenset},
    {"builtins", "frozenset", Global::builtin_frozenset},
    {"chumpy.ch", "Ch", Global::chumpy_ch},
    {"scipy.sparse.csc", "csc_matrix", Global::scipy_csc},
    {"scipy.sparse._csc", "csc_matrix", Global::scipy_csc},
};

const char* global_name(Global g) {
  for (const Allowed& a : kAllowed)
    if (a.which == g) return a.name;
  return "?";
}

bool is_string(const Value& v) { return v.kind == Kind::text || v.kind == Kind::bytes; }

// A count of integer-like values (Python 2 files write 0/1 for False/True).
bool is_int(const Value& v) { return v.kind == Kind::integer || v.kind == Kind::boolean; }

}  // namespace

std::string Pickle::text(const Value& v) const { return std::string(bytes(v)); }

const Value& Pickle::arg(const Value& tuple, size_t k, Kind kind, const char* what) const {
  if (k >= tuple.items.size()) error(Errc::format, std::string(what) + ": argument " + std::to_string(k) + " missing");
  const Value& v = values_[tuple.items[k]];
  const bool ok = v.kind == kind || (kind == Kind::integer && is_int(v)) ||
                  (kind == Kind::text && is_string(v));
  if (!ok)
    error(Errc::format, std::string(what) + ": argument " + std::to_string(k) + " is a " +
                            kind_name(v) + " (unexpected)");
  return v;
}

uint32_t Pickle::global(std::string_view module, std::string_view name) {
  for (const Allowed& a : kAllowed)
    if (module == a.module && name == a.name) {
      Value v;
      v.kind = Kind::global;
      v.cls = a.which;
      return make(v);
    }
  error(Errc::format, "global '" + std::string(module) + "." + std::string(name) +
                          "' is refused: a model file holds only numpy arrays, chumpy Ch and scipy "
                          "csc_matrix objects, and mvfit never calls anything a pickle names");
}

uint32_t Pickle::reduce(uint32_t callable, uint32_t args_id) {
  const Value& f = values_[callable];
  const Value& args = values_[args_id];
  if (f.kind != Kind::global) error(Errc::format, std::string("REDUCE of a ") + kind_name(f));
  if (args.kind != Kind::tuple) error(Errc::format, std::string("REDUCE arguments are a ") + kind_name(args));
  const size_t n = args.items.size();
  switch (f.cls) {
    case Global::np_reconstruct: {  // _reconstruct(ndarray, (0,), b'b'): an empty array to BUILD
      const Value& cls = arg(args, 0, Kind::global, "numpy _reconstruct");
      if (cls.cls != Global::np_ndarray || n != 3)
        error(Errc::format, "numpy _reconstruct of something other than numpy.ndarray");
      Value v;
      v.kind = Kind::ndarray;
      v.aux = uint32_t(arrays_.size());
      arrays_.emplace_back();
      return make(std::move(v));
    }
    case Global::np_dtype: return make_dtype(args);
    case Global::np_scalar: return make_scalar(args);
    case Global::codecs_encode: return latin1_bytes(args);
    case Global::copyreg_reconstructor: {  // _reconstructor(cls, object, None)
      const Value& cls = arg(args, 0, Kind::global, "copyreg._reconstructor");
      const Value& base = arg(args, 1, Kind::global, "copyreg._reconstructor");
      if (n != 3 || (cls.cls != Global::chumpy_ch && cls.cls != Global::scipy_csc) ||
          base.cls != Global::builtin_object || values_[args.items[2]].kind != Kind::none)
        error(Errc::format, "copyreg._reconstructor is accepted for (chumpy Ch or scipy "
                            "csc_matrix, object, None) only");
      Value v;
      v.kind = Kind::object;
      v.cls = cls.cls;
      return make(std::move(v));
    }
    case Global::builtin_set:
    case Global::builtin_frozenset: {  // set() or set(list)
      if (n > 1) error(Errc::format, "set() takes at most one argument");
      std::vector<uint32_t> items;
      if (n == 1) {
        const Value& src = values_[args.items[0]];
        if (src.kind != Kind::list && src.kind != Kind::tuple && src.kind != Kind::set)
          error(Errc::format, std::string("set() of a ") + kind_name(src));
        items = src.items;
      }
      Value v;
      v.kind = Kind::set;
      const uint32_t id = make(std::move(v));  // f and args are not used after this
      add_items(id, items);
      return id;
    }
    default:
      error(Errc::format, std::string("'") + global_name(f.cls) + "' cannot be called (REDUCE)");
  }
}

uint32_t Pickle::newobj(uint32_t cls_id, uint32_t args_id, uint32_t kwargs_id) {
  const Value& cls = values_[cls_id];
  const Value& args = values_[args_id];
  const Value& kwargs = values_[kwargs_id];
  if (cls.kind != Kind::global || (cls.cls != Global::chumpy_ch && cls.cls != Global::scipy_csc))
    error(Errc::format, std::string("NEWOBJ of a ") + kind_name(cls) +
                            (cls.kind == Kind::global ? std::string(" '") + global_name(cls.cls) + "'" : "") +
                            " (only chumpy Ch and scipy csc_matrix are made this way)");
  if (args.kind != Kind::tuple || !args.items.empty() ||
      (kwargs.kind != Kind::none && (kwargs.kind != Kind::dict || !kwargs.items.empty())))
    error(Errc::format, "NEWOBJ with arguments (the model files' objects have none)");
  Value v;
  v.kind = Kind::object;
  v.cls = cls.cls;
  return make(std::move(v));
}

void Pickle::build(uint32_t target_id, uint32_t state_id) {
  Value& t = values_[target_id];
  const Value& state = values_[state_id];
  if (t.kind != Kind::dtype && t.kind != Kind::ndarray && t.kind != Kind::object)
    error(Errc::format, std::string("BUILD on a ") + kind_name(t));
  if (t.built) error(Errc::format, std::string("BUILD twice on one ") + kind_name(t));
  if (t.kind == Kind::dtype) build_dtype(t, state);
  else if (t.kind == Kind::ndarray) build_ndarray(target_id, state);
  else {
    if (state.kind != Kind::dict)
      error(Errc::format, std::string("the state of a ") + kind_name(t) + " is a " + kind_name(state) +
                              " (a dict expected)");
    add_items(target_id, {state_id});
  }
  values_[target_id].built = true;
}

// dtype('f8', align, copy): the descr, byte order '<' until BUILD says otherwise.
uint32_t Pickle::make_dtype(const Value& args) {
  const std::string obj = text(arg(args, 0, Kind::text, "numpy dtype"));
  if (args.items.size() != 3) error(Errc::format, "numpy dtype takes 3 arguments");
  size_t digits = 0;
  int width = 0;
  for (size_t k = 1; k < obj.size() && k < 8 && obj[k] >= '0' && obj[k] <= '9'; ++k, ++digits)
    width = width * 10 + (obj[k] - '0');
  const char kind = obj.empty() ? '?' : obj[0];
  const bool ok = digits > 0 && digits + 1 == obj.size() && width > 0 &&
                  ((kind == 'f' && (width == 4 || width == 8)) ||
                   ((kind == 'i' || kind == 'u') && (width == 1 || width == 2 || width == 4 || width == 8)) ||
                   (kind == 'b' && width == 1) || (kind == 'O' && (width == 4 || width == 8)) ||
                   ((kind == 'U' || kind == 'S') && width < (1 << 20)));
  if (!ok) error(Errc::format, "numpy dtype '" + obj + "' is not supported");
  ArrayInfo a;
  a.objects = kind == 'O';
  a.itemsize = a.objects ? 0 : kind == 'U' ? 4 * width : width;
  const bool one_byte = kind == 'b' || kind == 'S' || kind == 'O' || width == 1;
  a.descr = std::string(one_byte ? "|" : "<") + (a.objects ? std::string("O") : obj);
  Value v;
  v.kind = Kind::dtype;
  v.aux = uint32_t(arrays_.size());
  arrays_.push_back(std::move(a));
  return make(std::move(v));
}

// (3, byteorder, subarray, names, fields, elsize, alignment, flags): a plain dtype only.
void Pickle::build_dtype(Value& t, const Value& state) {
  if (state.kind != Kind::tuple || (state.items.size() != 8 && state.items.size() != 9))
    error(Errc::format, "numpy dtype state is not the 8-tuple numpy writes");
  const Value& version = arg(state, 0, Kind::integer, "numpy dtype state");
  const std::string order = text(arg(state, 1, Kind::text, "numpy dtype state"));
  if (version.i != 3 && version.i != 4) error(Errc::format, "numpy dtype state version " + std::to_string(version.i));
  for (size_t k = 2; k <= 4; ++k)
    if (values_[state.items[k]].kind != Kind::none)
      error(Errc::format, "structured or sub-array numpy dtypes are not supported");
  if (order != "<" && order != ">" && order != "|" && order != "=")
    error(Errc::format, "numpy dtype byte order '" + order + "'");
  std::string& descr = arrays_[t.aux].descr;
  if (descr[0] != '|' && order != "=") descr[0] = order[0];  // '=' is the writer's: little
}

// The ndarray state: (1, shape, dtype, is_fortran, data), or numpy's older
// (shape, dtype, is_fortran, data). data holds the raw bytes (a list for objects).
void Pickle::build_ndarray(uint32_t target_id, const Value& state) {
  Value& t = values_[target_id];
  if (state.kind != Kind::tuple || (state.items.size() != 5 && state.items.size() != 4))
    error(Errc::format, "numpy array state is not the tuple numpy writes");
  const size_t o = state.items.size() == 5 ? 1 : 0;
  if (o && arg(state, 0, Kind::integer, "numpy array state").i != 1)
    error(Errc::format, "numpy array state version is not 1");
  const Value& shape = arg(state, o, Kind::tuple, "numpy array state");
  const Value& dtype = arg(state, o + 1, Kind::dtype, "numpy array state");
  const Value& fortran = arg(state, o + 2, Kind::integer, "numpy array state");
  const Value& data = values_[state.items[o + 3]];
  ArrayInfo a = arrays_[dtype.aux];
  if (shape.items.size() > size_t(kMaxDims))
    error(Errc::format, "numpy array of " + std::to_string(shape.items.size()) + " dimensions");
  uint64_t count = 1;
  for (uint32_t d : shape.items) {
    const Value& dim = values_[d];
    if (dim.kind != Kind::integer || dim.i < 0) error(Errc::format, "numpy array shape has a non-size entry");
    if (dim.i > 0 && count > uint64_t(std::numeric_limits<int64_t>::max()) / uint64_t(dim.i))
      error(Errc::format, "numpy array shape overflows");
    count *= uint64_t(dim.i);
    a.shape.push_back(dim.i);
  }
  a.fortran = fortran.i != 0 && a.shape.size() > 1;
  if (a.objects) {
    if (data.kind != Kind::list || data.items.size() != count)
      error(Errc::format, "numpy object array data is not a list of " + std::to_string(count) + " items");
    add_items(target_id, {state.items[o + 3]});
  } else {
    if (data.kind != Kind::bytes)
      error(Errc::format, std::string("numpy array data is a ") + kind_name(data) + " (bytes expected)");
    const uint64_t size = bytes(data).size();
    if (count > size || count * uint64_t(a.itemsize) != size)
      error(Errc::shape, "numpy array data has " + std::to_string(size) + " bytes, shape " +
                             npy::shape_str(a.shape) + " of '" + a.descr + "' needs " +
                             std::to_string(count * uint64_t(a.itemsize)));
    t.view = data.view;
    t.owned = data.owned;
  }
  arrays_[t.aux] = std::move(a);
}

// scalar(dtype, bytes): one number, decoded as an .npy of shape () would be.
uint32_t Pickle::make_scalar(const Value& args) {
  const Value& dtype = arg(args, 0, Kind::dtype, "numpy scalar");
  const Value& data = arg(args, 1, Kind::bytes, "numpy scalar");
  const ArrayInfo& a = arrays_[dtype.aux];
  const char kind = a.descr[1];
  if (args.items.size() != 2 || !(kind == 'f' || kind == 'i' || kind == 'u' || kind == 'b') ||
      bytes(data).size() != size_t(a.itemsize))
    error(Errc::format, "numpy scalar of '" + a.descr + "' with " + std::to_string(bytes(data).size()) + " bytes");
  const NpyArray x = npy::decode(npy::header(a.descr, false, {}) + std::string(bytes(data)), "scalar");
  Value v;
  v.kind = kind == 'f' ? Kind::real : Kind::integer;
  v.d = x.data.at(0);
  v.i = int64_t(x.data.at(0));
  return make(std::move(v));
}

// _codecs.encode(str, 'latin1'): how Python 3 writes bytes at protocol 2.
uint32_t Pickle::latin1_bytes(const Value& args) {
  const Value& s = arg(args, 0, Kind::text, "_codecs.encode");
  const std::string enc = text(arg(args, 1, Kind::text, "_codecs.encode"));
  if (args.items.size() != 2 || s.kind != Kind::text || (enc != "latin1" && enc != "latin-1"))
    error(Errc::format, "_codecs.encode is accepted for (str, 'latin1') only");
  const std::string_view u = bytes(s);
  std::string out;
  out.reserve(u.size());
  for (size_t k = 0; k < u.size(); ++k) {  // UTF-8 of code points < 256
    const uint8_t c = uint8_t(u[k]);
    if (c < 0x80) {
      out += char(c);
    } else if ((c == 0xC2 || c == 0xC3) && k + 1 < u.size() && (uint8_t(u[k + 1]) & 0xC0) == 0x80) {
      out += char(((c & 0x03) << 6) | (uint8_t(u[k + 1]) & 0x3F));
      ++k;
    } else {
      error(Errc::format, "_codecs.encode: the string is not latin-1 (byte " + std::to_string(k) + ")");
    }
  }
  owned_.push_back(std::move(out));
  Value v;
  v.kind = Kind::bytes;
  v.owned = uint32_t(owned_.size() - 1);
  return make(std::move(v));
}

}  // namespace mvfit::io::pkl
