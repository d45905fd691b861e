// The pickle opcode machine (pickle.hpp): the stack, marks and memo, and the
// opcodes that make plain values. What the whitelisted globals do when REDUCE,
// NEWOBJ or BUILD reach them is in pickle_objects.cpp.
#include <cstring>

#include "io/pkl/pickle.hpp"

namespace mvfit::io::pkl {
namespace {

// Opcodes pickle.py defines that this reader does not accept, by name (a clear
// message: text protocol 0, instance creation, extension registry, persistent
// ids, out-of-band buffers).
const char* refused_name(uint8_t op) {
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

}  // namespace

Pickle::Pickle(std::string_view data, std::string name) : data_(data), name_(std::move(name)) {
  none_ = make(Value{});
  Value t;
  t.kind = Kind::boolean;
  t.i = 1;
  true_ = make(t);
  t.i = 0;
  false_ = make(t);
  run();
}

void Pickle::error(Errc code, const std::string& what) const {
  char op[8];
  std::snprintf(op, sizeof op, "0x%02x", unsigned(op_));
  fail(code, "'" + name_ + "': pickle offset " + std::to_string(op_at_) + " (opcode " + op + "): " + what);
}

uint32_t Pickle::make(Value v) {
  if (values_.size() >= kMaxValues)
    error(Errc::format, "more than " + std::to_string(kMaxValues) + " objects: not a model file");
  v.offset = op_at_;
  values_.push_back(std::move(v));
  return uint32_t(values_.size() - 1);
}

void Pickle::push(uint32_t id) {
  if (stack_.size() >= kMaxStack)
    error(Errc::format, "stack deeper than " + std::to_string(kMaxStack) + " entries");
  stack_.push_back(id);
}

uint32_t Pickle::pop() {
  if (stack_.empty() || (!marks_.empty() && marks_.back() == stack_.size()))
    error(Errc::format, "stack underflow");
  const uint32_t id = stack_.back();
  stack_.pop_back();
  return id;
}

uint32_t Pickle::top() const {
  if (stack_.empty() || (!marks_.empty() && marks_.back() == stack_.size()))
    error(Errc::format, "stack underflow");
  return stack_.back();
}

std::vector<uint32_t> Pickle::pop_mark() {
  if (marks_.empty()) error(Errc::format, "no MARK to pop to");
  std::vector<uint32_t> items(stack_.begin() + std::ptrdiff_t(marks_.back()), stack_.end());
  stack_.resize(marks_.back());
  marks_.pop_back();
  return items;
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

void Pickle::add_items(uint32_t container, const std::vector<uint32_t>& items) {
  int depth = values_[container].depth;
  for (uint32_t it : items) {
    if (it == container) error(Errc::format, "a container holds itself");
    depth = std::max(depth, values_[it].depth + 1);
  }
  if (depth > kMaxDepth)
    error(Errc::format, "containers nested deeper than " + std::to_string(kMaxDepth) + " levels");
  Value& c = values_[container];
  c.depth = uint16_t(depth);
  c.items.insert(c.items.end(), items.begin(), items.end());
}

void Pickle::run() {
  auto container = [&](Kind kind, std::vector<uint32_t> items) {
    Value v;
    v.kind = kind;
    const uint32_t id = make(std::move(v));
    add_items(id, items);
    push(id);
  };
  auto integer = [&](int64_t i) {
    Value v;
    v.kind = Kind::integer;
    v.i = i;
    push(make(v));
  };
  auto target = [&](Kind kind, const char* what) {
    const uint32_t id = top();
    if (values_[id].kind != kind)
      error(Errc::format, std::string(what) + " on a " + kind_name(values_[id]));
    return id;
  };
  auto memo_get = [&](uint64_t k) {
    auto it = memo_.find(uint32_t(k));
    if (it == memo_.end()) error(Errc::format, "memo index " + std::to_string(k) + " was never stored");
    push(it->second);
  };
  auto memo_put = [&](uint64_t k) {
    if (memo_.size() >= kMaxValues) error(Errc::format, "memo larger than " + std::to_string(kMaxValues));
    memo_[uint32_t(k)] = top();
  };
  while (true) {
    op_at_ = pos_;
    op_ = 0;
    op_ = uint8_t(take(1)[0]);
    switch (op_) {
      case 0x80: {  // PROTO
        const uint64_t v = le(1);
        if (op_at_ != 0) error(Errc::format, "PROTO after the start of the file");
        if (v < 2 || v > 4)
          error(Errc::format, "pickle protocol " + std::to_string(v) + " is not supported (2 to 4 are)");
        break;
      }
      case 0x95: {  // FRAME: a hint for buffering; only its length is checked
        const uint64_t n = le(8);
        if (n > data_.size() - pos_)
          error(Errc::truncated, "FRAME of " + std::to_string(n) + " bytes, the file has " +
                                     std::to_string(data_.size() - pos_) + " left");
        break;
      }
      case '.': {                        // STOP
        if (stack_.size() != 1 || !marks_.empty())
          error(Errc::format, "STOP with " + std::to_string(stack_.size()) + " values and " +
                                  std::to_string(marks_.size()) + " marks on the stack (1 and 0 expected)");
        if (pos_ != data_.size())
          error(Errc::format, std::to_string(data_.size() - pos_) + " bytes after STOP");
        root_ = stack_[0];
        return;
      }
      case '(':  // MARK
        if (marks_.size() >= kMaxMarks)
          error(Errc::format, "more than " + std::to_string(kMaxMarks) + " nested MARKs");
        marks_.push_back(stack_.size());
        break;
      case '0':  // POP (a value, or a MARK on top)
        if (!marks_.empty() && marks_.back() == stack_.size()) marks_.pop_back();
        else pop();
        break;
      case '1': pop_mark(); break;  // POP_MARK
      case '2': push(top()); break;  // DUP
      case 'N': push(none_); break;
      case 0x88: push(true_); break;
      case 0x89: push(false_); break;
      case 'J': integer(int32_t(uint32_t(le(4)))); break;  // BININT
      case 'K': integer(int64_t(le(1))); break;            // BININT1
      case 'M': integer(int64_t(le(2))); break;            // BININT2
      case 0x8a: push(read_long(le(1))); break;            // LONG1
      case 0x8b: {                                         // LONG4
        const int32_t n = int32_t(uint32_t(le(4)));
        if (n < 0) error(Errc::format, "negative length");
        push(read_long(uint64_t(n)));
        break;
      }
      case 'G': {  // BINFLOAT: big-endian IEEE double
        const std::string_view s = take(8);
        uint64_t u = 0;
        for (char c : s) u = (u << 8) | uint8_t(c);
        Value v;
        v.kind = Kind::real;
        std::memcpy(&v.d, &u, 8);
        push(make(v));
        break;
      }
      case 'U': push(read_string(Kind::bytes, le(1))); break;  // SHORT_BINSTRING (py2 str)
      case 'T': {                                             // BINSTRING (py2 str)
        const int32_t n = int32_t(uint32_t(le(4)));
        if (n < 0) error(Errc::format, "negative length");
        push(read_string(Kind::bytes, uint64_t(n)));
        break;
      }
      case 'X': push(read_string(Kind::text, le(4))); break;     // BINUNICODE
      case 0x8c: push(read_string(Kind::text, le(1))); break;    // SHORT_BINUNICODE
      case 0x8d: push(read_string(Kind::text, le(8))); break;    // BINUNICODE8
      case 'C': push(read_string(Kind::bytes, le(1))); break;    // SHORT_BINBYTES
      case 'B': push(read_string(Kind::bytes, le(4))); break;    // BINBYTES
      case 0x8e: push(read_string(Kind::bytes, le(8))); break;   // BINBYTES8
      case ')': container(Kind::tuple, {}); break;               // EMPTY_TUPLE
      case 't': container(Kind::tuple, pop_mark()); break;       // TUPLE
      case 0x85: { const uint32_t a = pop(); container(Kind::tuple, {a}); break; }
      case 0x86: {
        const uint32_t b = pop(), a = pop();
        container(Kind::tuple, {a, b});
        break;
      }
      case 0x87: {
        const uint32_t c = pop(), b = pop(), a = pop();
        container(Kind::tuple, {a, b, c});
        break;
      }
      case ']': container(Kind::list, {}); break;          // EMPTY_LIST
      case 'l': container(Kind::list, pop_mark()); break;  // LIST
      case '}': container(Kind::dict, {}); break;          // EMPTY_DICT
      case 'd': {                                          // DICT
        std::vector<uint32_t> kv = pop_mark();
        if (kv.size() % 2) error(Errc::format, "DICT with an odd number of items");
        container(Kind::dict, std::move(kv));
        break;
      }
      case 0x8f: container(Kind::set, {}); break;  // EMPTY_SET
      case 0x91: container(Kind::set, pop_mark()); break;  // FROZENSET
      case 'a': {  // APPEND
        const uint32_t v = pop();
        add_items(target(Kind::list, "APPEND"), {v});
        break;
      }
      case 'e': {  // APPENDS
        const std::vector<uint32_t> items = pop_mark();
        add_items(target(Kind::list, "APPENDS"), items);
        break;
      }
      case 0x90: {  // ADDITEMS
        const std::vector<uint32_t> items = pop_mark();
        add_items(target(Kind::set, "ADDITEMS"), items);
        break;
      }
      case 's': {  // SETITEM
        const uint32_t v = pop(), k = pop();
        add_items(target(Kind::dict, "SETITEM"), {k, v});
        break;
      }
      case 'u': {  // SETITEMS
        const std::vector<uint32_t> kv = pop_mark();
        if (kv.size() % 2) error(Errc::format, "SETITEMS with an odd number of items");
        add_items(target(Kind::dict, "SETITEMS"), kv);
        break;
      }
      case 'c': {  // GLOBAL
        const std::string_view module = line();
        push(global(module, line()));
        break;
      }
      case 0x93: {  // STACK_GLOBAL
        const uint32_t n = pop(), m = pop();
        if (values_[m].kind != Kind::text || values_[n].kind != Kind::text)
          error(Errc::format, "STACK_GLOBAL needs two strings");
        push(global(bytes(values_[m]), bytes(values_[n])));
        break;
      }
      case 'R': {  // REDUCE
        const uint32_t args = pop(), f = pop();
        push(reduce(f, args));
        break;
      }
      case 0x81: {  // NEWOBJ
        const uint32_t args = pop(), cls = pop();
        push(newobj(cls, args, none_));
        break;
      }
      case 0x92: {  // NEWOBJ_EX
        const uint32_t kwargs = pop(), args = pop(), cls = pop();
        push(newobj(cls, args, kwargs));
        break;
      }
      case 'b': {  // BUILD
        const uint32_t state = pop();
        build(top(), state);
        break;
      }
      case 'q': memo_put(le(1)); break;                 // BINPUT
      case 'r': memo_put(le(4)); break;                 // LONG_BINPUT
      case 0x94: memo_put(memo_.size()); break;         // MEMOIZE
      case 'h': memo_get(le(1)); break;                 // BINGET
      case 'j': memo_get(le(4)); break;                 // LONG_BINGET
      default:
        if (const char* n = refused_name(op_))
          error(Errc::format, std::string("opcode ") + n + " is not supported by mvfit's model reader");
        error(Errc::format, "unknown opcode");
    }
  }
}

const Value* Pickle::get(const Value& dict, std::string_view key) const {
  for (size_t k = dict.items.size(); k >= 2; k -= 2) {
    const Value& kv = values_[dict.items[k - 2]];
    if ((kv.kind == Kind::text || kv.kind == Kind::bytes) && bytes(kv) == key)
      return &values_[dict.items[k - 1]];
  }
  return nullptr;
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
