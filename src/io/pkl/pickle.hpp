// A strict reader of Python pickles (protocols 2 to 4; binary opcodes) that holds
// exactly what the official SMPL / SMPL-H / SMPL-X .pkl model files hold: dicts,
// lists, tuples, sets, strings, bytes, ints, floats, None, booleans, numpy arrays
// and dtypes, numpy scalars, chumpy `Ch` objects and scipy `csc_matrix` objects.
//
// Nothing is executed or imported: the pickle's GLOBAL names are looked up in a
// fixed whitelist (pickle_objects.cpp) and its REDUCE / NEWOBJ / BUILD opcodes are
// interpreted as the data constructors they are for those names only. Anything
// else - another global, an unknown or unsupported opcode, a truncated file, a
// memo reference never defined, a length beyond the file, more than kMaxValues
// objects or nesting deeper than kMaxDepth - throws mvfit::Error naming the file,
// the offset and the opcode or global. Memory is bounded by the file size and
// the limits below: no allocation is sized by a length read from the file
// before that length is checked against the bytes that remain.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/common/error.hpp"

namespace mvfit::io::pkl {

enum class Kind : uint8_t {
  none, boolean, integer, real, text, bytes,  // text: UTF-8; bytes: also Python 2's str
  tuple, list, dict, set,
  global,   // a whitelisted class or function (Value::cls)
  dtype,    // numpy.dtype; Value::aux indexes Pickle::arrays
  ndarray,  // numpy.ndarray; Value::aux indexes Pickle::arrays
  object,   // chumpy Ch or scipy csc_matrix (Value::cls); items = {state} once built
};

// The names a pickle may use; everything else is refused at its GLOBAL opcode.
enum class Global : uint8_t {
  none, np_reconstruct, np_ndarray, np_dtype, np_scalar, codecs_encode,
  copyreg_reconstructor, builtin_object, builtin_set, builtin_frozenset,
  chumpy_ch, scipy_csc,
};

struct Value {
  Kind kind = Kind::none;
  Global cls = Global::none;  // global: which one; object: its class
  bool built = false;         // dtype, ndarray, object: BUILD has set its state
  uint16_t depth = 0;         // containers: nesting levels below
  uint32_t aux = 0;           // dtype / ndarray: index into Pickle::arrays
  uint32_t owned = 0;         // text / bytes / ndarray data held by Pickle (0: view)
  int64_t i = 0;              // boolean, integer
  double d = 0;               // real
  size_t offset = 0;          // the opcode that made it, for messages
  std::string_view view;      // text / bytes / ndarray data inside the file
  std::vector<uint32_t> items;  // tuple, list, set; dict: key, value, key, value...
};

// What a numpy dtype or array says about its data.
struct ArrayInfo {
  std::string descr;            // numpy's spelling, "<f8", "|u1", "<U5", "|O"
  std::vector<int64_t> shape;   // ndarray
  bool fortran = false;         // ndarray data in Fortran order
  bool objects = false;         // dtype object: the array's items are values
  int itemsize = 0;             // bytes per element (0 for objects)
};

// The name of an opcode this reader accepts ("GLOBAL"), of one it refuses by
// name ("INST", "PUT (text protocol 0)"), or null.
const char* opcode_name(uint8_t op);
const char* refused_opcode_name(uint8_t op);

class Pickle {
 public:
  static constexpr size_t kMaxValues = size_t(1) << 20;  // objects in one file
  static constexpr size_t kMaxStack = size_t(1) << 20;   // stack entries
  static constexpr size_t kMaxMarks = 256;                // open MARKs
  static constexpr int kMaxDepth = 100;                   // container nesting
  static constexpr int kMaxDims = 32;                     // ndarray dimensions

  // Parses the whole of `data` (which must outlive the Pickle); `name` (the file)
  // starts every error message.
  Pickle(std::string_view data, std::string name);

  const Value& root() const { return values_[root_]; }
  const Value& at(uint32_t id) const { return values_[id]; }
  const ArrayInfo& array(const Value& v) const { return arrays_[v.aux]; }
  // The bytes of a text (UTF-8), bytes or ndarray value.
  std::string_view bytes(const Value& v) const {
    return v.owned ? std::string_view(owned_[v.owned]) : v.view;
  }
  // The value of string key `key` in a dict (the last one, as Python keeps), or null.
  const Value* get(const Value& dict, std::string_view key) const;
  const std::string& name() const { return name_; }
  static const char* kind_name(const Value& v);

 private:
  // The opcode machine (pickle.cpp).
  void run();
  uint32_t make(Value v);
  uint32_t pop();
  uint32_t top() const;
  std::vector<uint32_t> pop_mark();
  void push(uint32_t id);
  void add_items(uint32_t container, const std::vector<uint32_t>& items);
  uint32_t read_string(Kind kind, uint64_t n);
  uint32_t read_long(uint64_t n);
  std::string_view take(uint64_t n);
  uint64_t le(int n);
  std::string_view line();
  [[noreturn]] void error(Errc code, const std::string& what) const;

  // What the whitelisted names do (pickle_objects.cpp).
  uint32_t global(std::string_view module, std::string_view name);
  uint32_t reduce(uint32_t callable, uint32_t args);
  uint32_t newobj(uint32_t cls, uint32_t args, uint32_t kwargs);
  void build(uint32_t target, uint32_t state);
  void build_dtype(Value& target, const Value& state);
  void build_ndarray(uint32_t target, const Value& state);
  uint32_t make_dtype(const Value& args);
  uint32_t make_scalar(const Value& args);
  uint32_t latin1_bytes(const Value& args);
  const Value& arg(const Value& tuple, size_t k, Kind kind, const char* what) const;
  std::string text(const Value& v) const;  // a text or bytes value as a string

  std::string_view data_;
  std::string name_;
  size_t pos_ = 0, op_at_ = 0;
  uint8_t op_ = 0;
  std::vector<Value> values_;
  std::vector<ArrayInfo> arrays_;
  std::vector<std::string> owned_{std::string()};  // [0] unused: "no owned bytes"
  std::vector<uint32_t> stack_;
  std::vector<size_t> marks_;
  std::unordered_map<uint32_t, uint32_t> memo_;
  uint32_t root_ = 0, none_ = 0, true_ = 0, false_ = 0;
};

}  // namespace mvfit::io::pkl
