// SMPL-format .npz model files (design.md section 2): reader and writer.
//
// load_model_npz reads v_template, shapedirs, posedirs, J_regressor, weights,
// kintree_table, f (float32 or float64; integer arrays of any common int dtype)
// and mvfit's optional landmark_names / landmark_vertices / joint_names, then
// validates and finalizes the model. J (the joint count) comes from kintree_table
// (2, J); J_regressor (J, N), weights (N, J) and posedirs (N, 3, 9(J-1)) follow it. Failures throw mvfit::Error with a precise code:
//   io (cannot open), format (not a zip/npz or bad .npy header), truncated,
//   missing (key absent), shape (wrong shape/dtype), nonfinite, tree, weights.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/model.hpp"

namespace mvfit::io {

// One array of a .npz, converted to double (numeric dtypes) or to strings
// ('<U' / 'S' dtypes). Shape is C order as numpy reports it.
struct NpyArray {
  std::vector<int64_t> shape;
  std::string dtype;                 // numpy descr as stored, e.g. "<f4", "<i8", "<U12"
  std::vector<double> data;          // numeric arrays, C order
  std::vector<std::string> strings;  // string arrays, C order
  // Writing only: every value is 0 and `data` is left empty, so a large zero array
  // (the pose correctives SMPL tools expect) costs no memory before encoding.
  bool all_zero = false;
  int64_t size() const;              // product of shape (1 for a scalar)
};

// Reads every array of a .npz (stored or deflated members). Throws mvfit::Error:
// io (cannot open), format (not a zip, or a member is not .npy), truncated.
std::map<std::string, NpyArray> read_npz(const std::string& path);

// As above, but decodes only the members named in `keys` (others, whatever their
// dtype, are skipped unread; absent keys are simply not in the result). Used by
// load_model_npz so that extra keys of official files (object arrays, ...) are
// never an error.
std::map<std::string, NpyArray> read_npz(const std::string& path,
                                         const std::vector<std::string>& keys);

// As read_npz(path, keys), from an .npz held in memory (data, size bytes; not
// copied, must stay valid during the call). `name` stands for the path in messages.
std::map<std::string, NpyArray> read_npz_buffer(const void* data, size_t size,
                                                const std::string& name,
                                                const std::vector<std::string>& keys);

// The undecoded .npy members named in `keys` (absent keys are not in the result),
// from the file `path`, or from `size` bytes at `data` when data is not null (then
// `path` only names it in messages). For loaders that convert large arrays
// straight into their own storage (npy::parse / npy::to_doubles). An in-memory
// archive of stored (uncompressed) members - the embedded default model - is
// viewed in place, CRCs checked: nothing is copied.
struct NpzMembers {
  std::map<std::string, std::string_view> views;  // into the caller's buffer
  std::map<std::string, std::string> owned;       // read with libzip
  bool has(const std::string& key) const { return views.count(key) || owned.count(key); }
  std::string_view get(const std::string& key) const {  // key must be present
    auto v = views.find(key);
    return v != views.end() ? v->second : std::string_view(owned.at(key));
  }
};
NpzMembers read_npz_members(const std::string& path, const void* data, size_t size,
                            const std::vector<std::string>& keys);

// Writes arrays as a .npz (numeric arrays as '<f8' unless dtype is "<i4"/"<i8",
// string arrays as '<U'); atomic like save_model_npz.
void write_npz(const std::string& path, const std::map<std::string, NpyArray>& arrays);

// posedirs is optional: absent, or present and all zero, the model has none
// (Model::posedirs empty).
Model load_model_npz(const std::string& path);

// As load_model_npz, from an .npz in memory; the model is called `name`.
Model load_model_npz_buffer(const void* data, size_t size, const std::string& name);

// The keys load_model_npz reads (the rest of a file is skipped unread).
const std::vector<std::string>& model_keys();

// The model of .npy members already in memory (the pickle reader's arrays,
// src/io/pkl), checked exactly as load_model_npz checks a file's; `name` (the
// file) starts the messages.
Model load_model_members(NpzMembers members, const std::string& name);

// Writes every key above (float64 arrays, int32 faces/kintree, landmark_names
// and, unless they are the defaults for J, joint_names as numpy '<U' arrays). A
// model without pose correctives gets an all-zero float32 posedirs
// (N, 3, 9(J-1)): smplx and other SMPL tools require the key. Writes to a temporary file and renames it, so a failed
// write never leaves a partial file at path.
void save_model_npz(const Model& model, const std::string& path);

}  // namespace mvfit::io
