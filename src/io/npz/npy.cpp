// .npy decoding and encoding. The header is a Python dict literal
// {'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }; we parse exactly
// that grammar (string, bool and int-tuple values) rather than evaluating it.
#include "io/npz/npy.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <limits>

#include "core/common/error.hpp"

namespace mvfit::io {

int64_t NpyArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

namespace npy {
namespace {

const char kMagic[] = "\x93NUMPY";

[[noreturn]] void bad_header(const std::string& key, const std::string& why) {
  fail(Errc::format, "'" + key + ".npy': bad .npy header: " + why);
}

// ---- header dict parser ----
struct Header {
  std::string descr;
  bool has_descr = false, has_order = false, has_shape = false;
  bool descr_is_list = false;  // structured dtype: not supported
  bool fortran = false;
  std::vector<int64_t> shape;
};

class Parser {
 public:
  Parser(const std::string& s, const std::string& key) : s_(s), key_(key) {}

  Header parse() {
    Header h;
    skip();
    expect('{');
    for (;;) {
      skip();
      if (peek() == '}') { ++i_; break; }
      const std::string k = string_lit();
      skip();
      expect(':');
      skip();
      if (k == "descr") {
        if (peek() == '[') { h.descr_is_list = true; skip_balanced(); }
        else h.descr = string_lit();
        h.has_descr = true;
      } else if (k == "fortran_order") {
        h.fortran = boolean();
        h.has_order = true;
      } else if (k == "shape") {
        h.shape = tuple();
        h.has_shape = true;
      } else {
        bad_header(key_, "unexpected key '" + k + "'");
      }
      skip();
      if (peek() == ',') { ++i_; continue; }
      skip();
      expect('}');
      break;
    }
    if (!h.has_descr || !h.has_order || !h.has_shape)
      bad_header(key_, "needs 'descr', 'fortran_order' and 'shape'");
    return h;
  }

 private:
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void skip() { while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n')) ++i_; }
  void expect(char c) {
    if (peek() != c) bad_header(key_, std::string("expected '") + c + "' at offset " + std::to_string(i_));
    ++i_;
  }
  std::string string_lit() {
    const char q = peek();
    if (q != '\'' && q != '"') bad_header(key_, "expected a string at offset " + std::to_string(i_));
    ++i_;
    std::string out;
    while (i_ < s_.size() && s_[i_] != q) out += s_[i_++];
    expect(q);
    return out;
  }
  bool boolean() {
    if (s_.compare(i_, 4, "True") == 0) { i_ += 4; return true; }
    if (s_.compare(i_, 5, "False") == 0) { i_ += 5; return false; }
    bad_header(key_, "fortran_order must be True or False");
  }
  std::vector<int64_t> tuple() {
    std::vector<int64_t> dims;
    expect('(');
    for (;;) {
      skip();
      if (peek() == ')') { ++i_; break; }
      if (peek() < '0' || peek() > '9') bad_header(key_, "shape must be a tuple of non-negative integers");
      int64_t v = 0;
      while (peek() >= '0' && peek() <= '9') {
        if (v > (std::numeric_limits<int64_t>::max() - 9) / 10) bad_header(key_, "shape dimension too large");
        v = v * 10 + (s_[i_++] - '0');
      }
      if (peek() == 'L') ++i_;  // Python 2 long suffix
      dims.push_back(v);
      skip();
      if (peek() == ',') { ++i_; continue; }
      expect(')');
      break;
    }
    return dims;
  }
  void skip_balanced() {
    int depth = 0;
    do {
      const char c = peek();
      if (c == '\0') bad_header(key_, "unterminated descr list");
      if (c == '[' || c == '(') ++depth;
      if (c == ']' || c == ')') --depth;
      ++i_;
    } while (depth > 0);
  }

  const std::string& s_;
  const std::string& key_;
  size_t i_ = 0;
};

// ---- dtypes ----
enum class Kind { f, i, u, b, U, S };
struct Dtype {
  Kind kind;
  int size;         // bytes per element
  bool big = false; // big-endian
};

Dtype parse_dtype(const std::string& d, const std::string& key) {
  size_t p = 0;
  bool big = false;
  if (!d.empty() && (d[0] == '<' || d[0] == '>' || d[0] == '|' || d[0] == '=')) {
    big = d[0] == '>';
    p = 1;
  }
  if (p >= d.size()) bad_header(key, "empty descr");
  const char k = d[p++];
  int64_t n = 0;
  if (p >= d.size()) n = -1;
  for (; p < d.size(); ++p) {
    if (d[p] < '0' || d[p] > '9' || n > 1000000) { n = -1; break; }
    n = n * 10 + (d[p] - '0');
  }
  auto unsupported = [&]() -> Dtype {
    fail(Errc::shape, "'" + key + "': unsupported dtype '" + d +
                          "' (mvfit reads float, int, uint, bool, unicode and bytes arrays)");
  };
  if (n < 0) return unsupported();
  switch (k) {
    case 'f': if (n == 4 || n == 8) return {Kind::f, int(n), big}; break;
    case 'i': if (n == 1 || n == 2 || n == 4 || n == 8) return {Kind::i, int(n), big}; break;
    case 'u': if (n == 1 || n == 2 || n == 4 || n == 8) return {Kind::u, int(n), big}; break;
    case 'b': if (n == 1) return {Kind::b, 1, false}; break;
    case 'U': if (n >= 1) return {Kind::U, int(4 * n), big}; break;
    case 'S': if (n >= 1) return {Kind::S, int(n), false}; break;
    default: break;
  }
  return unsupported();
}

// Reads an unsigned little/big-endian integer of `size` bytes.
uint64_t load_bits(const unsigned char* p, int size, bool big) {
  uint64_t v = 0;
  for (int k = 0; k < size; ++k) {
    const int idx = big ? k : size - 1 - k;
    v = (v << 8) | p[idx];
  }
  return v;
}

double to_double(const unsigned char* p, const Dtype& t) {
  const uint64_t bits = load_bits(p, t.size, t.big);
  switch (t.kind) {
    case Kind::f:
      if (t.size == 4) { uint32_t b = uint32_t(bits); float f; std::memcpy(&f, &b, 4); return f; }
      else { double f; std::memcpy(&f, &bits, 8); return f; }
    case Kind::i: {
      const int sh = 64 - 8 * t.size;  // sign-extend
      return double(int64_t(bits << sh) >> sh);
    }
    case Kind::u: return double(bits);
    case Kind::b: return bits ? 1.0 : 0.0;
    default: return 0.0;
  }
}

void append_utf8(std::string& out, uint32_t cp, const std::string& key) {
  if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
    fail(Errc::format, "'" + key + ".npy': invalid unicode code point " + std::to_string(cp));
  if (cp < 0x80) out += char(cp);
  else if (cp < 0x800) { out += char(0xC0 | (cp >> 6)); out += char(0x80 | (cp & 0x3F)); }
  else if (cp < 0x10000) {
    out += char(0xE0 | (cp >> 12)); out += char(0x80 | ((cp >> 6) & 0x3F)); out += char(0x80 | (cp & 0x3F));
  } else {
    out += char(0xF0 | (cp >> 18)); out += char(0x80 | ((cp >> 12) & 0x3F));
    out += char(0x80 | ((cp >> 6) & 0x3F)); out += char(0x80 | (cp & 0x3F));
  }
}

std::string to_string(const unsigned char* p, const Dtype& t, const std::string& key) {
  std::string out;
  if (t.kind == Kind::S) {
    int len = t.size;
    while (len > 0 && p[len - 1] == 0) --len;  // numpy pads with NULs
    out.assign(reinterpret_cast<const char*>(p), size_t(len));
    return out;
  }
  int n = t.size / 4;
  while (n > 0 && load_bits(p + 4 * (n - 1), 4, t.big) == 0) --n;
  for (int k = 0; k < n; ++k) append_utf8(out, uint32_t(load_bits(p + 4 * k, 4, t.big)), key);
  return out;
}

// File position of C-order element `c` when the file is in Fortran order.
int64_t fortran_offset(int64_t c, const std::vector<int64_t>& shape) {
  int64_t off = 0, stride = 1;
  std::vector<int64_t> idx(shape.size());
  for (size_t d = shape.size(); d-- > 0;) { idx[d] = c % shape[d]; c /= shape[d]; }
  for (size_t d = 0; d < shape.size(); ++d) { off += idx[d] * stride; stride *= shape[d]; }
  return off;
}

}  // namespace

std::string shape_str(const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (size_t k = 0; k < shape.size(); ++k) {
    if (k) s += ", ";
    s += std::to_string(shape[k]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

Parsed parse(std::string_view bytes, const std::string& key) {
  const std::string name = "'" + key + ".npy'";
  const size_t magic_len = 6;
  if (bytes.size() < magic_len) {
    if (bytes.compare(0, bytes.size(), kMagic, bytes.size()) == 0)
      fail(Errc::truncated, name + ": member ends inside the .npy magic (" +
                                std::to_string(bytes.size()) + " bytes)");
    bad_header(key, "not a .npy array (no \\x93NUMPY magic)");
  }
  if (bytes.compare(0, magic_len, kMagic, magic_len) != 0)
    bad_header(key, "not a .npy array (no \\x93NUMPY magic)");
  if (bytes.size() < 8) fail(Errc::truncated, name + ": member ends inside the .npy version");
  const int major = static_cast<unsigned char>(bytes[6]);
  if (major < 1 || major > 3)
    bad_header(key, "unsupported .npy version " + std::to_string(major) + "." +
                        std::to_string(static_cast<unsigned char>(bytes[7])));
  const size_t len_bytes = major == 1 ? 2 : 4;
  const size_t pre = 8 + len_bytes;
  if (bytes.size() < pre) fail(Errc::truncated, name + ": member ends inside the .npy header length");
  const uint64_t hlen = load_bits(reinterpret_cast<const unsigned char*>(bytes.data()) + 8,
                                  int(len_bytes), false);
  if (bytes.size() - pre < hlen)
    fail(Errc::truncated, name + ": header announces " + std::to_string(hlen) +
                              " bytes but only " + std::to_string(bytes.size() - pre) + " follow");
  const std::string text(bytes.substr(pre, size_t(hlen)));
  const Header h = Parser(text, key).parse();
  if (h.descr_is_list)
    fail(Errc::shape, name + ": structured dtypes are not supported");
  const Dtype t = parse_dtype(h.descr, key);

  Parsed out;
  out.shape = h.shape;
  out.dtype = h.descr;
  const size_t data_off = pre + size_t(hlen);
  const uint64_t avail = bytes.size() - data_off;
  // Element count without overflow: stop as soon as it exceeds what is there.
  uint64_t count = 1;
  bool zero = false;
  for (int64_t d : h.shape) if (d == 0) zero = true;
  if (zero) count = 0;
  else
    for (int64_t d : h.shape) {
      if (uint64_t(d) > avail / uint64_t(t.size) || count > avail / uint64_t(t.size) / uint64_t(d)) {
        fail(Errc::truncated, name + ": shape " + shape_str(h.shape) + " of '" + h.descr +
                                  "' needs more than the " + std::to_string(avail) +
                                  " data bytes present");
      }
      count *= uint64_t(d);
    }
  const uint64_t need = count * uint64_t(t.size);
  if (avail < need)
    fail(Errc::truncated, name + ": shape " + shape_str(h.shape) + " of '" + h.descr + "' needs " +
                              std::to_string(need) + " data bytes, only " + std::to_string(avail) +
                              " present");
  if (avail > need)
    fail(Errc::format, name + ": " + std::to_string(avail - need) +
                           " unexpected bytes after the array data");

  out.data = reinterpret_cast<const unsigned char*>(bytes.data()) + data_off;
  out.count = count;
  out.text = t.kind == Kind::U || t.kind == Kind::S;
  out.kind = static_cast<int>(t.kind);
  out.size = t.size;
  out.big = t.big;
  out.fortran = h.fortran && h.shape.size() > 1;
  return out;
}

namespace {
Dtype dtype_of(const Parsed& p) { return Dtype{static_cast<Kind>(p.kind), p.size, p.big}; }
}  // namespace

void to_doubles(const Parsed& p, double* out) {
  const Dtype t = dtype_of(p);
  // The common case - little-endian float32 / float64, C order - in one tight loop
  // (a model's arrays are millions of values; the general path costs ~10 ns each).
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  const bool host_little = true;
#else
  const bool host_little = false;
#endif
  if (host_little && !p.fortran && !t.big && t.kind == Kind::f && (t.size == 4 || t.size == 8)) {
    if (t.size == 8) {
      if (p.count) std::memcpy(out, p.data, size_t(p.count) * 8);
    } else {
      for (uint64_t c = 0; c < p.count; ++c) {
        float f;
        std::memcpy(&f, p.data + 4 * c, 4);
        out[c] = f;
      }
    }
    return;
  }
  for (uint64_t c = 0; c < p.count; ++c) {
    const int64_t src = p.fortran ? fortran_offset(int64_t(c), p.shape) : int64_t(c);
    out[c] = to_double(p.data + size_t(src) * size_t(t.size), t);
  }
}

NpyArray decode(const std::string& bytes, const std::string& key) {
  const Parsed p = parse(bytes, key);
  NpyArray a;
  a.shape = p.shape;
  a.dtype = p.dtype;
  if (!p.text) {
    a.data.resize(size_t(p.count));
    to_doubles(p, a.data.data());
    return a;
  }
  const Dtype t = dtype_of(p);
  a.strings.resize(size_t(p.count));
  for (uint64_t c = 0; c < p.count; ++c) {
    const int64_t src = p.fortran ? fortran_offset(int64_t(c), p.shape) : int64_t(c);
    a.strings[c] = to_string(p.data + size_t(src) * size_t(t.size), t, key);
  }
  return a;
}

}  // namespace npy
}  // namespace mvfit::io
