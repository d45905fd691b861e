// .npz = a zip archive of .npy members (numpy.savez / savez_compressed).
// The zip layer is libzip; this file maps its failures to mvfit's codes:
// a file that starts like a zip but cannot be opened as one was cut short
// (its central directory, at the end, is gone) -> truncated; anything else that
// is not a zip -> format.
#include <sys/stat.h>
#include <unistd.h>
#include <zip.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <string_view>

#include "core/common/error.hpp"
#include "io/npz/npy.hpp"
#include "io/npz/npz.hpp"

namespace mvfit::io {
namespace {

std::string zip_message(int ze) {
  zip_error_t e;
  zip_error_init_with_code(&e, ze);
  std::string s = zip_error_strerror(&e);
  zip_error_fini(&e);
  return s;
}

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
using ZipPtr = std::unique_ptr<zip_t, ZipCloser>;

// Opens path read-only with precise errors (see the file comment).
ZipPtr open_archive(const std::string& path) {
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) fail(Errc::io, "cannot open '" + path + "': " + std::strerror(errno));
  struct stat st{};
  const bool is_dir = fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode);
  unsigned char head[4] = {0, 0, 0, 0};
  const size_t got = is_dir ? 0 : std::fread(head, 1, 4, fp);
  std::fclose(fp);
  if (is_dir) fail(Errc::io, "cannot open '" + path + "': is a directory");
  if (got == 0) fail(Errc::truncated, "'" + path + "' is empty (0 bytes): not a complete .npz");
  static const unsigned char kLocal[4] = {'P', 'K', 3, 4};
  const bool zip_start = std::memcmp(head, kLocal, got) == 0;

  int ze = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_RDONLY, &ze);
  if (!z) {
    if (ze == ZIP_ER_OPEN || ze == ZIP_ER_READ || ze == ZIP_ER_SEEK || ze == ZIP_ER_MEMORY)
      fail(ze == ZIP_ER_MEMORY ? Errc::nomem : Errc::io,
           "cannot read '" + path + "': " + zip_message(ze));
    if (zip_start)
      fail(Errc::truncated, "'" + path + "' starts as a zip archive but is cut short (" +
                                zip_message(ze) + ")");
    fail(Errc::format, "'" + path + "' is not an .npz file (not a zip archive: " +
                           zip_message(ze) + ")");
  }
  return ZipPtr(z);
}

// Opens an in-memory archive (the embedded default model); `name` names it in messages.
ZipPtr open_buffer(const void* data, size_t size, const std::string& name) {
  if (!data || size == 0) fail(Errc::truncated, "'" + name + "' is empty: not a complete .npz");
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(data, size, 0, &err);
  if (!src) {
    const std::string why = zip_error_strerror(&err);
    zip_error_fini(&err);
    fail(Errc::nomem, "'" + name + "': " + why);
  }
  zip_t* z = zip_open_from_source(src, ZIP_RDONLY, &err);
  if (!z) {
    const std::string why = zip_error_strerror(&err);
    zip_error_fini(&err);
    zip_source_free(src);
    fail(Errc::format, "'" + name + "' is not an .npz archive (" + why + ")");
  }
  zip_error_fini(&err);
  return ZipPtr(z);
}

uint32_t le(const unsigned char* p, int n) {
  uint32_t v = 0;
  for (int k = n - 1; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}

// The .npy members of an in-memory zip whose members are all stored (not
// compressed, no zip64), as views into the buffer, their CRCs checked: what
// mvfit's embedded default model is, so loading it copies nothing. Returns false
// for any other archive (the caller then reads it with libzip).
bool stored_views(const void* data, size_t size, std::map<std::string, std::string_view>& out) {
  const auto* b = static_cast<const unsigned char*>(data);
  if (size < 22) return false;
  const size_t eocd = size - 22;  // no archive comment
  if (le(b + eocd, 4) != 0x06054b50) return false;
  const uint32_t entries = le(b + eocd + 10, 2), cd_size = le(b + eocd + 12, 4),
                 cd_off = le(b + eocd + 16, 4);
  if (size_t(cd_off) + cd_size > eocd) return false;
  size_t p = cd_off;
  for (uint32_t i = 0; i < entries; ++i) {
    if (p + 46 > eocd || le(b + p, 4) != 0x02014b50) return false;
    const uint32_t method = le(b + p + 10, 2), crc = le(b + p + 16, 4), csize = le(b + p + 20, 4),
                   usize = le(b + p + 24, 4), nlen = le(b + p + 28, 2), xlen = le(b + p + 30, 2),
                   clen = le(b + p + 32, 2), loc = le(b + p + 42, 4);
    if (method != 0 || csize != usize || csize == 0xFFFFFFFFu || p + 46 + nlen + xlen + clen > eocd)
      return false;
    const std::string name(reinterpret_cast<const char*>(b + p + 46), nlen);
    if (size_t(loc) + 30 > cd_off || le(b + loc, 4) != 0x04034b50) return false;
    const size_t start = size_t(loc) + 30 + le(b + loc + 26, 2) + le(b + loc + 28, 2);
    if (start + csize > cd_off) return false;
    if (uint32_t(crc32(0L, b + start, csize)) != crc) return false;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0)
      out.emplace(name.substr(0, name.size() - 4),
                  std::string_view(reinterpret_cast<const char*>(b + start), csize));
    p += 46 + nlen + xlen + clen;
  }
  return !out.empty();
}

std::string read_member(zip_t* z, zip_uint64_t index, const std::string& path,
                        const std::string& name, zip_uint64_t size) {
  zip_file_t* f = zip_fopen_index(z, index, 0);
  if (!f) {
    const int ze = zip_error_code_zip(zip_get_error(z));
    fail(ze == ZIP_ER_EOF ? Errc::truncated : Errc::format,
         "'" + path + "': cannot open member '" + name + "': " + zip_message(ze));
  }
  // Read in chunks, not into a buffer of the recorded size: a damaged header can
  // claim gigabytes for a member of a few bytes, and memory must follow the data.
  std::string buf;
  buf.reserve(size_t(std::min<zip_uint64_t>(size, zip_uint64_t(64) << 20)));  // no regrowth for real members
  zip_int64_t n = 0;
  while (zip_uint64_t(n) < size) {
    const zip_uint64_t want = std::min<zip_uint64_t>(size - zip_uint64_t(n), zip_uint64_t(1) << 20);
    buf.resize(size_t(n) + size_t(want));
    const zip_int64_t got = zip_fread(f, &buf[size_t(n)], want);
    if (got < 0) {
      n = -1;
      break;
    }
    n += got;
    if (got == 0) break;  // the data ends before the recorded size
  }
  if (n >= 0) buf.resize(size_t(n));
  // One more read must hit the end: that is when libzip verifies the CRC.
  char extra = 0;
  const zip_int64_t tail = n >= 0 && zip_uint64_t(n) == size ? zip_fread(f, &extra, 1) : 0;
  if (tail < 0) n = -1;
  int ze = n < 0 ? zip_error_code_zip(zip_file_get_error(f)) : 0;
  zip_fclose(f);
  if (tail > 0)
    fail(Errc::format, "'" + path + "': member '" + name + "' is longer than its recorded size");
  if (n < 0) {
    const Errc c = ze == ZIP_ER_EOF ? Errc::truncated
                   : (ze == ZIP_ER_READ || ze == ZIP_ER_SEEK) ? Errc::io
                                                               : Errc::format;
    fail(c, "'" + path + "': cannot read member '" + name + "': " + zip_message(ze));
  }
  if (zip_uint64_t(n) != size)
    fail(Errc::truncated, "'" + path + "': member '" + name + "' has " + std::to_string(n) +
                              " of its " + std::to_string(size) + " bytes");
  return buf;
}

// The raw bytes of the .npy members (wanted ones, or all when null), by key.
std::map<std::string, std::string> members(ZipPtr z, const std::string& path,
                                           const std::set<std::string>* wanted) {
  const zip_int64_t entries = zip_get_num_entries(z.get(), 0);
  std::map<std::string, std::string> out;
  std::set<std::string> seen;
  for (zip_int64_t i = 0; i < entries; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(z.get(), zip_uint64_t(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME))
      fail(Errc::format, "'" + path + "': unreadable zip entry " + std::to_string(i));
    const std::string name = st.name;
    if (name.size() < 5 || name.compare(name.size() - 4, 4, ".npy") != 0) continue;
    const std::string key = name.substr(0, name.size() - 4);
    if (!seen.insert(key).second)
      fail(Errc::format, "'" + path + "': member '" + name + "' appears twice");
    if (wanted && !wanted->count(key)) continue;
    if (!(st.valid & ZIP_STAT_SIZE))
      fail(Errc::format, "'" + path + "': member '" + name + "' has no size");
    out.emplace(key, read_member(z.get(), zip_uint64_t(i), path, name, st.size));
  }
  if (seen.empty())
    fail(Errc::format, "'" + path + "' is a zip archive without .npy members, not an .npz");
  return out;
}

std::map<std::string, NpyArray> read_impl(ZipPtr z, const std::string& path,
                                          const std::set<std::string>* wanted) {
  std::map<std::string, NpyArray> out;
  for (const auto& [key, bytes] : members(std::move(z), path, wanted)) {
    try {
      out.emplace(key, npy::decode(bytes, key));
    } catch (const Error& e) {
      fail(e.code(), "'" + path + "': " + e.what());
    }
  }
  return out;
}

}  // namespace

std::map<std::string, NpyArray> read_npz(const std::string& path) {
  return read_impl(open_archive(path), path, nullptr);
}

std::map<std::string, NpyArray> read_npz(const std::string& path,
                                         const std::vector<std::string>& keys) {
  const std::set<std::string> wanted(keys.begin(), keys.end());
  return read_impl(open_archive(path), path, &wanted);
}

std::map<std::string, NpyArray> read_npz_buffer(const void* data, size_t size,
                                                const std::string& name,
                                                const std::vector<std::string>& keys) {
  const std::set<std::string> wanted(keys.begin(), keys.end());
  return read_impl(open_buffer(data, size, name), name, &wanted);
}

NpzMembers read_npz_members(const std::string& path, const void* data, size_t size,
                            const std::vector<std::string>& keys) {
  const std::set<std::string> wanted(keys.begin(), keys.end());
  NpzMembers out;
  std::map<std::string, std::string_view> all;
  if (data && stored_views(data, size, all)) {
    for (const auto& [k, v] : all)
      if (wanted.count(k)) out.views.emplace(k, v);
    return out;
  }
  out.owned = members(data ? open_buffer(data, size, path) : open_archive(path), path, &wanted);
  return out;
}

void write_npz(const std::string& path, const std::map<std::string, NpyArray>& arrays) {
  if (arrays.empty()) fail(Errc::inval, "write_npz: no arrays to write to '" + path + "'");
  // Encode everything first: an invalid array fails before any file is touched.
  std::vector<std::pair<std::string, std::string>> members;
  for (const auto& [key, a] : arrays) {
    if (key.empty()) fail(Errc::inval, "write_npz: empty array name");
    members.emplace_back(key + ".npy", npy::encode(a, key));
  }

  // Write next to the target and rename, so path is either the old file or
  // the complete new one.
  static std::atomic<unsigned> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(getpid()) + "." +
                          std::to_string(counter.fetch_add(1));
  int ze = 0;
  zip_t* z = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &ze);
  if (!z) fail(Errc::io, "cannot create '" + tmp + "': " + zip_message(ze));
  auto abort_with = [&](const std::string& why) {
    zip_discard(z);
    std::remove(tmp.c_str());
    fail(Errc::io, "cannot write '" + path + "': " + why);
  };
  for (const auto& [name, bytes] : members) {
    zip_source_t* src = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    if (!src) abort_with(zip_error_strerror(zip_get_error(z)));
    const zip_int64_t idx = zip_file_add(z, name.c_str(), src, ZIP_FL_ENC_UTF_8);
    if (idx < 0) {
      zip_source_free(src);
      abort_with(zip_error_strerror(zip_get_error(z)));
    }
    // Deflate at the fastest level: the zero pose correctives written for SMPL
    // tools shrink ~1000x, and numpy / smplx read deflated members (savez_compressed).
    zip_set_file_compression(z, zip_uint64_t(idx), ZIP_CM_DEFLATE, 1);
  }
  if (zip_close(z) != 0) {
    const std::string why = zip_error_strerror(zip_get_error(z));
    abort_with(why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    fail(Errc::io, "cannot rename '" + tmp + "' to '" + path + "': " + why);
  }
}

}  // namespace mvfit::io
