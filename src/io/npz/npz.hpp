// SMPL-format .npz model files (design.md section 2): reader and writer.
//
// load_model_npz reads v_template, shapedirs, posedirs, J_regressor, weights,
// kintree_table, f (float32 or float64; integer arrays of any common int dtype)
// and mvfit's optional landmark_names / landmark_vertices, then validates and
// finalizes the model. Failures throw mvfit::Error with a precise code:
//   io (cannot open), format (not a zip/npz or bad .npy header), truncated,
//   missing (key absent), shape (wrong shape/dtype), nonfinite, tree, weights.
#pragma once

#include <cstdint>
#include <map>
#include <string>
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

// Writes arrays as a .npz (numeric arrays as '<f8' unless dtype is "<i4"/"<i8",
// string arrays as '<U'); atomic like save_model_npz.
void write_npz(const std::string& path, const std::map<std::string, NpyArray>& arrays);

Model load_model_npz(const std::string& path);

// Writes every key above (float64 arrays, int32 faces/kintree, landmark_names
// as a numpy '<U' array). Writes to a temporary file and renames it, so a failed
// write never leaves a partial file at path.
void save_model_npz(const Model& model, const std::string& path);

}  // namespace mvfit::io
