// The pickle opcode machine (pickle.hpp): the stack, marks and memo, and the
// opcodes that make plain values. Their operands and names are read in
// pickle_operands.cpp; what the whitelisted globals do when REDUCE, NEWOBJ or
// BUILD reach them is in pickle_objects.cpp.
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "io/pkl/pickle.hpp"

namespace mvfit::io::pkl {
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
  const char* known = opcode_name(op_);
  if (pos_ == op_at_)  // the opcode itself could not be read
    fail(code, "'" + name_ + "': pickle offset " + std::to_string(op_at_) + ": " + what);
  fail(code, "'" + name_ + "': pickle offset " + std::to_string(op_at_) + " (opcode " + op +
                 (known ? std::string(" ") + known : std::string()) + "): " + what);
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
    if (pos_ == data_.size()) error(Errc::truncated, "the file ends before the pickle's STOP");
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
        if (const char* n = refused_opcode_name(op_))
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

}  // namespace mvfit::io::pkl
