// .npy encoding (the writer half of npy.hpp). Output is what numpy.save writes:
// magic, version 1.0 (2.0 if the header exceeds 65535 bytes), a header dict
// padded with spaces to a multiple of 64 bytes and ended by '\n', then C-order data.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/common/error.hpp"
#include "io/npz/npy.hpp"

namespace mvfit::io::npy {
namespace {

void store_le(std::string& out, uint64_t v, int size) {
  for (int k = 0; k < size; ++k) out += char((v >> (8 * k)) & 0xFF);
}

// Decodes one UTF-8 string into code points (invalid bytes are an argument error).
std::vector<uint32_t> utf8_to_cps(const std::string& s, const std::string& key) {
  std::vector<uint32_t> cps;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    int n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > s.size()) fail(Errc::inval, "'" + key + "': string is not valid UTF-8");
    uint32_t cp = n == 1 ? c : n == 2 ? (c & 0x1F) : n == 3 ? (c & 0x0F) : (c & 0x07);
    for (int k = 1; k < n; ++k) {
      const unsigned char d = s[i + k];
      if ((d >> 6) != 2) fail(Errc::inval, "'" + key + "': string is not valid UTF-8");
      cp = (cp << 6) | (d & 0x3F);
    }
    cps.push_back(cp);
    i += size_t(n);
  }
  return cps;
}

struct IntRange { double lo, hi; };

}  // namespace

std::string encode(const NpyArray& a, const std::string& key) {
  for (int64_t d : a.shape)
    if (d < 0) fail(Errc::inval, "'" + key + "': negative dimension in shape " + shape_str(a.shape));
  const int64_t n = a.size();
  const bool is_text = !a.strings.empty() || (!a.dtype.empty() &&
      (a.dtype.find('U') != std::string::npos || a.dtype.find('S') != std::string::npos));
  std::string descr;
  std::string body;
  if (is_text) {
    if (int64_t(a.strings.size()) != n)
      fail(Errc::inval, "'" + key + "': " + std::to_string(a.strings.size()) +
                            " strings for shape " + shape_str(a.shape));
    const bool bytes = a.dtype.rfind("|S", 0) == 0 || a.dtype.rfind("S", 0) == 0;
    if (bytes) {
      size_t w = 1;
      for (const auto& s : a.strings) w = std::max(w, s.size());
      descr = "|S" + std::to_string(w);
      for (const auto& s : a.strings) { body += s; body.append(w - s.size(), '\0'); }
    } else {
      std::vector<std::vector<uint32_t>> cps;
      size_t w = 1;
      for (const auto& s : a.strings) { cps.push_back(utf8_to_cps(s, key)); w = std::max(w, cps.back().size()); }
      descr = "<U" + std::to_string(w);
      for (const auto& c : cps) {
        for (uint32_t cp : c) store_le(body, cp, 4);
        body.append(4 * (w - c.size()), '\0');
      }
    }
  } else {
    if (a.all_zero ? !a.data.empty() : int64_t(a.data.size()) != n)
      fail(Errc::inval, "'" + key + "': " + std::to_string(a.data.size()) +
                            " values for shape " + shape_str(a.shape) +
                            (a.all_zero ? " (an all_zero array holds none)" : ""));
    descr = a.dtype.empty() ? "<f8" : a.dtype;
    int size = 8;
    bool integer = false;
    IntRange range{0, 0};
    if (descr == "<f8") size = 8;
    else if (descr == "<f4") size = 4;
    else if (descr == "<i4") { size = 4; integer = true; range = {-2147483648.0, 2147483647.0}; }
    else if (descr == "<i8") { size = 8; integer = true; range = {-9007199254740992.0, 9007199254740992.0}; }
    else if (descr == "<u4") { size = 4; integer = true; range = {0, 4294967295.0}; }
    else if (descr == "|u1") { size = 1; integer = true; range = {0, 255}; }
    else if (descr == "|b1") { size = 1; integer = true; range = {0, 1}; }
    else fail(Errc::inval, "'" + key + "': cannot write dtype '" + descr + "'");
    if (a.all_zero) body.assign(size_t(n) * size_t(size), '\0');  // 0 and 0.0 are all-zero bytes
    else body.reserve(size_t(n) * size_t(size));
    for (int64_t k = 0; !a.all_zero && k < n; ++k) {
      const double v = a.data[size_t(k)];
      if (integer) {
        if (!(v >= range.lo && v <= range.hi) || v != std::floor(v))
          fail(Errc::inval, "'" + key + "': value " + std::to_string(v) + " at index " +
                                std::to_string(k) + " does not fit dtype '" + descr + "'");
        const int64_t iv = int64_t(v);
        store_le(body, uint64_t(iv), size);
      } else if (size == 4) {
        const float f = float(v);
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        store_le(body, bits, 4);
      } else {
        uint64_t bits;
        std::memcpy(&bits, &v, 8);
        store_le(body, bits, 8);
      }
    }
  }

  return header(descr, false, a.shape) + body;
}

std::string header(const std::string& descr, bool fortran, const std::vector<int64_t>& shape) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " +
                     (fortran ? "True" : "False") + ", 'shape': " + shape_str(shape) + ", }";
  // Pad so magic + version + length + dict + '\n' is a multiple of 64 bytes.
  const bool v2 = dict.size() + 1 + 10 > 65535;
  const size_t pre = v2 ? 12 : 10;
  size_t total = pre + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  std::string out("\x93NUMPY", 6);
  out += char(v2 ? 2 : 1);
  out += char(0);
  store_le(out, dict.size(), v2 ? 4 : 2);
  out += dict;
  return out;
}

}  // namespace mvfit::io::npy
