// SMPL-format .npz model files (design.md section 2): reader and writer.
//
// load_model_npz reads v_template, shapedirs, posedirs, J_regressor, weights,
// kintree_table, f (float32 or float64; integer arrays of any common int dtype)
// and mvfit's optional landmark_names / landmark_vertices, then validates and
// finalizes the model. Failures throw mvfit::Error with a precise code:
//   io (cannot open), format (not a zip/npz or bad .npy header), truncated,
//   missing (key absent), shape (wrong shape/dtype), nonfinite, tree, weights.
#pragma once

#include <string>

#include "core/model/model.hpp"

namespace mvfit::io {

Model load_model_npz(const std::string& path);

// Writes every key above (float64 arrays, int32 faces/kintree, landmark_names
// as a numpy '<U' array). Writes to a temporary file and renames it, so a failed
// write never leaves a partial file at path.
void save_model_npz(const Model& model, const std::string& path);

}  // namespace mvfit::io
