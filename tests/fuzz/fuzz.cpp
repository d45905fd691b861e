// Mutations, seed writers and the per-case contract of the fuzz suites (fuzz.hpp).
#include "fuzz.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include <zlib.h>

#include "mvfit/mvfit.h"
#include "temp_dir.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace fuzz {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail_msg("cannot read %s", path.c_str());
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  f.close();
  if (!f) fail_msg("cannot write %s", path.c_str());
}

// ---- mutations ----

namespace {

const char* const kNumbers[] = {"NaN", "nan", "Infinity", "-Infinity", "inf", "-inf", "1e308",
                                "1e309", "-1e308", "-0", "-0.0", "1e-320", "0", "-1", "-2",
                                "2147483647", "2147483648", "-2147483648", "-2147483649", "4294967296",
                                "9223372036854775807", "-9223372036854775808", "9223372036854775808",
                                "18446744073709551616", "99999999999999999999999999", "1e19",
                                "-9223372036854775809", "0x10", ".5", "1.", "1e", "--1", "+1"};
const char* const kValues[] = {"null", "true", "false", "\"s\"", "\"\"", "{}", "[]", "[[]]",
                               "0", "-1", "{\"a\": 1}", "[1, 2]", "[null]", "1e400"};

bool is_num_start(const std::string& s, size_t i) {
  const char c = s[i];
  if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-')) return false;
  return i == 0 || !(std::isalnum(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '.' ||
                     s[i - 1] == '_' || s[i - 1] == '-');
}

size_t num_end(const std::string& s, size_t i) {
  size_t j = i + 1;
  while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) ||
                          std::strchr(".eE+-", s[j])))
    ++j;
  return j;
}

// End (one past) of the bracketed value opening at i ('[' / '{' / '('), strings
// skipped; npos if unbalanced.
size_t bracket_end(const std::string& s, size_t i) {
  int depth = 0;
  bool in_str = false;
  for (size_t j = i; j < s.size(); ++j) {
    const char c = s[j];
    if (in_str) {
      if (c == '\\') ++j;
      else if (c == '"') in_str = false;
    } else if (c == '"') {
      in_str = true;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      if (--depth == 0) return j + 1;
    }
  }
  return std::string::npos;
}

// The first position >= at (wrapping) where pred holds, or npos.
template <class P>
size_t find_from(const std::string& s, size_t at, P pred) {
  for (size_t k = 0; k < s.size(); ++k) {
    const size_t i = (at + k) % s.size();
    if (pred(i)) return i;
  }
  return std::string::npos;
}

// [begin, end) of the first value (number, string, array, object) at or after
// at, wrapping; {npos, npos} if there is none.
std::pair<size_t, size_t> value_span(const std::string& s, size_t at) {
  const size_t none = std::string::npos;
  const size_t i = find_from(s, at, [&](size_t k) {
    return is_num_start(s, k) || s[k] == '[' || s[k] == '{' || s[k] == '"';
  });
  if (i == none) return {none, none};
  const size_t q = s[i] == '"' ? s.find('"', i + 1) : none;
  const size_t e = s[i] == '"' ? (q == none ? none : q + 1)
                   : s[i] == '[' || s[i] == '{' ? bracket_end(s, i)
                                                : num_end(s, i);
  return e == none ? std::make_pair(none, none) : std::make_pair(i, e);
}

}  // namespace

Mutator::Mutator(unsigned seed, bool text) : text_(text) {
  const char* shift = std::getenv("MVFIT_FUZZ_SEED");
  rng_.seed(seed + (shift ? unsigned(std::strtoul(shift, nullptr, 10)) : 0u));
}

size_t Mutator::pick(const std::string& s, const std::vector<std::pair<size_t, size_t>>& hot) {
  if (!hot.empty() && rng_() % 4 != 0) {
    const auto& r = hot[rng_() % hot.size()];
    const size_t b = std::min(r.first, s.size() - 1), e = std::min(r.second, s.size());
    if (e > b) return b + rng_() % (e - b);
  }
  return rng_() % s.size();
}

void Mutator::byte_edit(std::string& s, size_t at) {
  const char extremes[] = {'\x00', '\x7f', '\x80', '\xff'};
  switch (rng_() % 6) {
    case 0: s[at] = char(rng_()); break;
    case 1: s[at] = extremes[rng_() % 4]; break;
    case 2: s.insert(s.begin() + std::ptrdiff_t(at), char(rng_())); break;
    case 3: s.erase(at, 1 + rng_() % 8); break;
    case 4: s.insert(at, s.substr(rng_() % s.size(), 1 + rng_() % 64)); break;
    default:  // a 4-byte little-endian field (a zip size, an offset) set to an extreme
      for (size_t k = at; k < at + 4 && k < s.size(); ++k) s[k] = extremes[rng_() % 4];
  }
}

bool Mutator::text_edit(std::string& s, size_t at, bool semantic) {
  switch (rng_() % (semantic ? 3 : 6)) {
    case 0: {  // a number replaced
      const size_t i = find_from(s, at, [&](size_t k) { return is_num_start(s, k); });
      if (i == std::string::npos) return false;
      s.replace(i, num_end(s, i) - i, kNumbers[rng_() % std::size(kNumbers)]);
      return true;
    }
    case 1: {  // a string's contents emptied, made huge or invalid UTF-8
      const size_t i = s.find('"', at);
      const size_t j = i == std::string::npos ? i : s.find('"', i + 1);
      if (j == std::string::npos) return false;
      const char* odd[] = {"", "\xff\xfe", "\xc3", "\\u0000", "\\ud800", "a\nb", "\\"};
      const unsigned k = rng_() % 9;
      s.replace(i + 1, j - i - 1, k < 7 ? std::string(odd[k]) : std::string(65536, 'x'));
      return true;
    }
    case 2: {  // a value replaced by one of another type
      const auto [i, e] = value_span(s, at);
      if (i == std::string::npos) return false;
      s.replace(i, e - i, kValues[rng_() % std::size(kValues)]);
      return true;
    }
    case 3: {  // a value (scalar or not) wrapped in deep nesting
      const auto [i, e] = value_span(s, at);
      if (i == std::string::npos) return false;
      const size_t levels[] = {2, 64, 5000, 100000};
      const size_t n = levels[rng_() % 4];
      s.insert(e, std::string(n, ']'));
      s.insert(i, std::string(n, '['));
      return true;
    }
    case 4: {  // a line duplicated or dropped
      const size_t b = s.rfind('\n', at), e = s.find('\n', at);
      const size_t lb = b == std::string::npos ? 0 : b + 1;
      const size_t le = e == std::string::npos ? s.size() : e + 1;
      if (rng_() % 2) s.insert(lb, s.substr(lb, le - lb));
      else s.erase(lb, le - lb);
      return true;
    }
    default: {  // unbalanced brackets / quotes
      const char* junk[] = {"[", "]", "{", "}", "\"", ",", ":", "=", "<", ">", "\t\n", "- "};
      s.insert(at, junk[rng_() % std::size(junk)]);
      return true;
    }
  }
}

std::string Mutator::operator()(std::string s, const std::vector<std::pair<size_t, size_t>>& hot) {
  // Half the text mutants get one well-formed change (a number, a string, a
  // value's type), so the readers' checks are reached, not only their parsers.
  if (text_ && !s.empty() && rng_() % 2 && text_edit(s, pick(s, hot), true)) return s;
  const int edits = 1 + int(rng_() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const size_t at = pick(s, hot);
    if (!(text_ && rng_() % 3 != 0 && text_edit(s, at, false))) byte_edit(s, std::min(at, s.size() - 1));
  }
  return s;
}

std::vector<std::string> truncations(const std::string& s, size_t step) {
  std::vector<std::string> out;
  for (size_t n = 0; n < s.size(); n += step) out.push_back(s.substr(0, n));
  return out;
}

// ---- seeds ----

std::string npy(const std::string& descr, const std::vector<int64_t>& shape,
                const std::string& data, bool fortran) {
  std::string dims;
  for (int64_t d : shape) dims += std::to_string(d) + ", ";
  if (shape.size() > 1) dims.erase(dims.size() - 2);  // (3,) but (2, 3)
  else if (!shape.empty()) dims.pop_back();
  std::string h = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
                  ", 'shape': (" + dims + "), }";
  while ((10 + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out = "\x93NUMPY\x01";
  out += '\0';
  out += char(h.size() & 0xff);
  out += char(h.size() >> 8);
  return out + h + data;
}

namespace {
template <class T, class V>
std::string raw(const std::vector<V>& v) {
  std::string d(v.size() * sizeof(T), '\0');
  for (size_t i = 0; i < v.size(); ++i) {
    const T x = static_cast<T>(v[i]);
    std::memcpy(&d[i * sizeof(T)], &x, sizeof(T));
  }
  return d;
}
}  // namespace

std::string npy_f8(const std::vector<int64_t>& sh, const std::vector<double>& v) { return npy("<f8", sh, raw<double>(v)); }
std::string npy_f4(const std::vector<int64_t>& sh, const std::vector<double>& v) { return npy("<f4", sh, raw<float>(v)); }
std::string npy_i8(const std::vector<int64_t>& sh, const std::vector<int64_t>& v) { return npy("<i8", sh, raw<int64_t>(v)); }
std::string npy_u4(const std::vector<int64_t>& sh, const std::vector<int64_t>& v) { return npy("<u4", sh, raw<uint32_t>(v)); }

std::string npy_str(const std::vector<std::string>& v) {
  size_t w = 1;
  for (const auto& s : v) w = std::max(w, s.size());
  std::string d;
  for (const auto& s : v)
    for (size_t i = 0; i < w; ++i) d += raw<uint32_t>(std::vector<uint32_t>{i < s.size() ? uint8_t(s[i]) : 0u});
  return npy("<U" + std::to_string(w), {int64_t(v.size())}, d);
}

std::string npy_reshape(const std::string& m, std::mt19937& rng) {
  if (m.size() < 10) return m;
  const size_t len = size_t(uint8_t(m[8])) + 256 * size_t(uint8_t(m[9]));
  const std::string h = m.substr(10, len), data = m.substr(std::min(m.size(), 10 + len));
  const size_t d0 = h.find("'descr': '") + 10, s0 = h.find("'shape': (") + 10;
  std::string descr = h.substr(d0, h.find('\'', d0) - d0);
  std::vector<int64_t> dims;
  for (const char* p = h.c_str() + s0; *p && *p != ')';) {
    char* end = nullptr;
    const long long v = std::strtoll(p, &end, 10);
    if (end == p) break;
    dims.push_back(v);
    p = end;
    while (*p == ',' || *p == ' ') ++p;
  }
  bool fortran = h.find("True") != std::string::npos;
  const char* descrs[] = {"<f8", "<f4", ">f8", "<f2", "<i8", "<u4", ">i4", "|u1", "|b1", "<U3",
                          "|S4", "|O", "<c16", "<V8", "<M8", "f8", "<f16", "<i0", ""};
  const int64_t sizes[] = {0, 1, -1, 2, 23, 25, 207, 2147483648LL, 4611686018427387904LL,
                           9223372036854775807LL};
  std::string body = data;
  switch (rng() % 5) {
    case 0: descr = descrs[rng() % std::size(descrs)]; break;
    case 1:
      if (!dims.empty()) {
        int64_t& d = dims[rng() % dims.size()];
        d = rng() % 2 ? d + (rng() % 2 ? 1 : -1) : sizes[rng() % std::size(sizes)];
      }
      break;
    case 2:
      if (rng() % 2 && !dims.empty()) dims.erase(dims.begin() + std::ptrdiff_t(rng() % dims.size()));
      else dims.insert(dims.begin() + std::ptrdiff_t(rng() % (dims.size() + 1)), int64_t(1 + rng() % 3));
      break;
    case 3: fortran = !fortran; break;
    default:  // data a few bytes short or long
      if (rng() % 2) body.resize(body.size() - std::min<size_t>(body.size(), 1 + rng() % 16));
      else body += std::string(1 + rng() % 16, '\x01');
  }
  return npy(descr, dims, body, fortran);
}

namespace {
void put(std::string& s, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s += char((v >> (8 * i)) & 0xff);
}
}  // namespace

std::string zip(const Members& members, bool compress) {
  std::string out, central;
  for (const auto& [name, data] : members) {
    const uint32_t crc = uint32_t(crc32(0, reinterpret_cast<const Bytef*>(data.data()), uInt(data.size())));
    std::string body = data;
    if (compress) {  // raw deflate (zip method 8)
      z_stream zs{};
      deflateInit2(&zs, 9, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY);
      body.assign(deflateBound(&zs, uLong(data.size())), '\0');
      zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
      zs.avail_in = uInt(data.size());
      zs.next_out = reinterpret_cast<Bytef*>(&body[0]);
      zs.avail_out = uInt(body.size());
      deflate(&zs, Z_FINISH);
      body.resize(zs.total_out);
      deflateEnd(&zs);
    }
    const size_t offset = out.size();
    auto header = [&](std::string& h, bool local) {
      put(h, local ? 0x04034b50 : 0x02014b50, 4);
      if (!local) put(h, 20, 2);  // version made by
      put(h, 20, 2);              // version needed
      put(h, 0, 2);               // flags
      put(h, compress ? 8 : 0, 2);
      put(h, 0, 4);  // time, date
      put(h, crc, 4);
      put(h, body.size(), 4);
      put(h, data.size(), 4);
      put(h, name.size(), 2);
      put(h, 0, 2);  // extra
      if (!local) {
        put(h, 0, 2);  // comment
        put(h, 0, 4);  // disk, internal attributes
        put(h, 0, 4);  // external attributes
        put(h, offset, 4);
      }
      h += name;
    };
    header(out, true);
    out += body;
    header(central, false);
  }
  const size_t cd = out.size();
  out += central;
  put(out, 0x06054b50, 4);
  put(out, 0, 4);
  put(out, members.size(), 2);
  put(out, members.size(), 2);
  put(out, central.size(), 4);
  put(out, cd, 4);
  put(out, 0, 2);
  return out;
}

std::vector<std::pair<size_t, size_t>> zip_hot(const std::string& z) {
  std::vector<std::pair<size_t, size_t>> hot;
  for (const char* sig : {"PK\x03\x04", "PK\x01\x02", "PK\x05\x06", "\x93NUMPY"})
    for (size_t p = z.find(sig); p != std::string::npos; p = z.find(sig, p + 1))
      hot.emplace_back(p, std::min(z.size(), p + (sig[0] == 'P' ? 46 : 128)));
  return hot;
}

// ---- the contract ----

int Tally::count(int code) const {
  auto it = codes.find(code);
  return it == codes.end() ? 0 : it->second;
}

void Tally::print() const {
  std::printf("%s: %d cases, slowest %.3f s (%zu bytes); outcomes:", name.c_str(), cases,
              slowest_s, slowest_size);
  for (const auto& kv : codes) std::printf(" %s %d", kv.first ? mvfit_error_code_name(kv.first) : "OK", kv.second);
  std::printf("\n");
  std::fflush(stdout);
}

void run_case(Tally& tally, const std::string& path, const std::string& bytes,
              const std::function<int(const std::string&)>& call) {
  spit(path, bytes);
  mvfit_error_clear();
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = call(path);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++tally.cases;
  ++tally.codes[rc];
  if (s > tally.slowest_s) {
    tally.slowest_s = s;
    tally.slowest_size = bytes.size();
  }
  const mvfit_error* e = mvfit_error_last();
  // MVFIT_EINTERNAL is an exception the reader did not expect: a bug, not an answer.
  const bool ok = rc == 0 || (rc < 0 && rc != MVFIT_EINTERNAL && e->code == rc && e->message && e->message[0] &&
                              std::strcmp(e->message, "no error") != 0);
  const bool slow = s > 2.0 + 2.0 * double(bytes.size()) / 1e6;
  if (!ok || slow) {
    // Kept in the working directory (ctest's: the build's tests/fuzz), not the scratch folder.
    const std::string keep = tally.name + "-" + std::to_string(tally.cases) + ".failing";
    spit(keep, bytes);
    fail_msg("%s case %d: %s (code %d, last error %d '%s', %.2f s); input kept in %s",
             tally.name.c_str(), tally.cases, slow ? "too slow" : "contract broken", rc, e->code,
             e->message ? e->message : "(null)", s, keep.c_str());
  }
}

const std::string& scratch() {
  static const std::string dir = mvfit::testing::make_temp_dir("mvfit-fuzz-");
  if (dir.empty()) fail_msg("cannot make a temporary folder");
  // Registered after dir is made, so it runs before dir is destroyed.
  // MVFIT_FUZZ_KEEP=1 keeps the folder: a case failing inside the loader's use left its input there.
  static const bool cleanup = !std::getenv("MVFIT_FUZZ_KEEP") &&
                              std::atexit([] { mvfit::testing::remove_temp_dir(dir); }) == 0;
  (void)cleanup;
  return dir;
}

}  // namespace fuzz
