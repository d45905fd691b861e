// The .npy array format (numpy's NEP 1, versions 1.0, 2.0 and 3.0): decoding one
// member's bytes into an NpyArray and encoding an NpyArray back to bytes.
// Internal to src/io/npz.
#pragma once

#include <string>
#include <string_view>

#include "io/npz/npz.hpp"

namespace mvfit::io::npy {

// Decodes a whole .npy byte string. `key` names the array in error messages.
// Throws mvfit::Error: format (bad magic/header/dtype syntax, trailing bytes),
// truncated (fewer bytes than the header announces), shape (a dtype mvfit does
// not read: complex, object, structured, datetime...).
NpyArray decode(const std::string& bytes, const std::string& key);

// The same checks as decode, without converting: the shape, the dtype and where
// the data sit in `bytes` (which must outlive the result).
struct Parsed {
  std::vector<int64_t> shape;
  std::string dtype;      // numpy descr as stored
  bool text = false;      // a string array ('<U' / 'S'): use decode
  uint64_t count = 0;     // elements
  const unsigned char* data = nullptr;
  int kind = 0, size = 0;  // internal dtype description for to_doubles
  bool big = false, fortran = false;
};
Parsed parse(std::string_view bytes, const std::string& key);

// Converts a parsed numeric array to `count` doubles in C order at out.
void to_doubles(const Parsed& p, double* out);

// Encodes an array as .npy (version 1.0, or 2.0 when the header needs it).
// Numeric arrays are written as '<f8' unless a.dtype is one of "<f4", "<i4",
// "<i8", "<u4", "|u1", "|b1"; string arrays as '<U' (or '|S' if a.dtype starts
// with "|S" or "S"). Throws mvfit::Error(inval) if data/strings do not match
// the shape or an integer dtype receives a non-integral / out-of-range value.
std::string encode(const NpyArray& a, const std::string& key);

// The .npy header (magic, version, padded dict) of an array of dtype `descr`
// (numpy's spelling, e.g. "<f8") and `shape`, its data in Fortran order when
// `fortran`: followed by the raw data it is a whole .npy (the pickle reader's
// arrays become .npz members this way, without decoding).
std::string header(const std::string& descr, bool fortran, const std::vector<int64_t>& shape);

// "(2, 3)" - numpy's way of printing a shape, used in messages.
std::string shape_str(const std::vector<int64_t>& shape);

}  // namespace mvfit::io::npy
