// The bytes of a pickle opcode: its operands (lengths checked against what the
// file holds before anything is taken) and its name for messages.
#include <cstring>

#include "io/pkl/pickle.hpp"

namespace mvfit::io::pkl {

// Opcodes pickle.py defines that this reader does not accept, by name (a clear
// message: text protocol 0, instance creation, extension registry, persistent
// ids, out-of-band buffers).
const char* refused_opcode_name(uint8_t op) {
  switch (op) {
    case 'I': return "INT (text protocol 0)";
    case 'L': return "LONG (text protocol 0)";
    case 'F': return "FLOAT (text protocol 0)";
    case 'S': return "STRING (text protocol 0)";
    case 'V': return "UNICODE (text protocol 0)";
    case 'p': return "PUT (text protocol 0)";
    case 'g': return "GET (text protocol 0)";
    case 'i': return "INST";
    case 'o': return "OBJ";
    case 'P': return "PERSID";
    case 'Q': return "BINPERSID";
    case 0x82: return "EXT1";
    case 0x83: return "EXT2";
    case 0x84: return "EXT4";
    case 0x96: return "BYTEARRAY8 (protocol 5)";
    case 0x97: return "NEXT_BUFFER (protocol 5)";
    case 0x98: return "READONLY_BUFFER (protocol 5)";
    default: return nullptr;
  }
}

// The accepted opcodes' names, for messages.
const char* opcode_name(uint8_t op) {
  static const struct { uint8_t op; const char* name; } kNames[] = {
      {0x80, "PROTO"}, {0x95, "FRAME"}, {'.', "STOP"}, {'(', "MARK"}, {'0', "POP"}, {'1', "POP_MARK"},
      {'2', "DUP"}, {'N', "NONE"}, {0x88, "NEWTRUE"}, {0x89, "NEWFALSE"}, {'J', "BININT"},
      {'K', "BININT1"}, {'M', "BININT2"}, {0x8a, "LONG1"}, {0x8b, "LONG4"}, {'G', "BINFLOAT"},
      {'U', "SHORT_BINSTRING"}, {'T', "BINSTRING"}, {'X', "BINUNICODE"}, {0x8c, "SHORT_BINUNICODE"},
      {0x8d, "BINUNICODE8"}, {'C', "SHORT_BINBYTES"}, {'B', "BINBYTES"}, {0x8e, "BINBYTES8"},
      {')', "EMPTY_TUPLE"}, {'t', "TUPLE"}, {0x85, "TUPLE1"}, {0x86, "TUPLE2"}, {0x87, "TUPLE3"},
      {']', "EMPTY_LIST"}, {'l', "LIST"}, {'}', "EMPTY_DICT"}, {'d', "DICT"}, {0x8f, "EMPTY_SET"},
      {0x91, "FROZENSET"}, {'a', "APPEND"}, {'e', "APPENDS"}, {0x90, "ADDITEMS"}, {'s', "SETITEM"},
      {'u', "SETITEMS"}, {'c', "GLOBAL"}, {0x93, "STACK_GLOBAL"}, {'R', "REDUCE"}, {0x81, "NEWOBJ"},
      {0x92, "NEWOBJ_EX"}, {'b', "BUILD"}, {'q', "BINPUT"}, {'r', "LONG_BINPUT"}, {0x94, "MEMOIZE"},
      {'h', "BINGET"}, {'j', "LONG_BINGET"}};
  for (const auto& n : kNames)
    if (n.op == op) return n.name;
  return nullptr;
}

std::string_view Pickle::take(uint64_t n) {
  if (n > data_.size() - pos_)
    error(Errc::truncated, "needs " + std::to_string(n) + " bytes, the file has " +
                               std::to_string(data_.size() - pos_) + " left");
  const std::string_view s = data_.substr(pos_, size_t(n));
  pos_ += size_t(n);
  return s;
}

uint64_t Pickle::le(int n) {
  const std::string_view s = take(uint64_t(n));
  uint64_t v = 0;
  for (int k = n - 1; k >= 0; --k) v = (v << 8) | uint8_t(s[size_t(k)]);
  return v;
}

// A GLOBAL operand: up to a newline, short (module and class names).
std::string_view Pickle::line() {
  const size_t end = data_.find('\n', pos_);
  if (end == std::string_view::npos) error(Errc::truncated, "GLOBAL name not ended by a newline");
  if (end - pos_ > 256) error(Errc::format, "GLOBAL name longer than 256 bytes");
  const std::string_view s = data_.substr(pos_, end - pos_);
  pos_ = end + 1;
  return s;
}

uint32_t Pickle::read_string(Kind kind, uint64_t n) {
  Value v;
  v.kind = kind;
  v.view = take(n);
  return make(std::move(v));
}

// LONG1 / LONG4: n bytes of little-endian two's complement; mvfit needs int64.
uint32_t Pickle::read_long(uint64_t n) {
  if (n > 8) error(Errc::format, "integer of " + std::to_string(n) + " bytes does not fit 64 bits");
  const std::string_view s = take(n);
  uint64_t u = 0;
  for (size_t k = n; k-- > 0;) u = (u << 8) | uint8_t(s[k]);
  if (n > 0 && n < 8 && (uint8_t(s[n - 1]) & 0x80)) u |= ~uint64_t(0) << (8 * n);  // sign-extend
  Value v;
  v.kind = Kind::integer;
  v.i = int64_t(u);
  return make(v);
}

const char* Pickle::kind_name(const Value& v) {
  switch (v.kind) {
    case Kind::none: return "None";
    case Kind::boolean: return "bool";
    case Kind::integer: return "int";
    case Kind::real: return "float";
    case Kind::text: return "str";
    case Kind::bytes: return "bytes";
    case Kind::tuple: return "tuple";
    case Kind::list: return "list";
    case Kind::dict: return "dict";
    case Kind::set: return "set";
    case Kind::global: return "class or function";
    case Kind::dtype: return "numpy dtype";
    case Kind::ndarray: return "numpy array";
    case Kind::object: return v.cls == Global::chumpy_ch ? "chumpy Ch" : "scipy csc_matrix";
  }
  return "value";
}

}  // namespace mvfit::io::pkl
