// The official SMPL / SMPL-H / SMPL-X .pkl model files (Python pickles of a dict
// of numpy arrays, chumpy Ch objects and a scipy csc_matrix J_regressor), read
// with the strict pickle reader of pickle.hpp - no Python, nothing executed.
//
// The dict's model keys (model_keys() of npz.hpp) become .npy members - numpy
// arrays as they are, a Ch as its array 'x', the sparse J_regressor as a dense
// (J, N) float64 array - and the model is built and validated by the very code
// that reads .npz files (load_model_members), so both formats mean the same.
// The other keys (J_regressor_prior, weights_prior, vert_sym_idxs, bs_style,
// hands_components*, ...) must parse but are not used.
#pragma once

#include <string>

#include "core/model/model.hpp"

namespace mvfit::io {

// True if the file starts with pickle's PROTO opcode (0x80): what
// mvfit_model_load uses to tell a .pkl from an .npz (a zip, "PK").
// False if it cannot be read (the .npz reader then reports why).
bool is_pickle_file(const std::string& path);

// Throws mvfit::Error: io (cannot open or read), format (not a pickle mvfit
// reads: a refused global or opcode, a malformed structure; the message names
// the offset and the opcode or global), truncated, and every code of
// load_model_npz for the arrays themselves (missing, shape, nonfinite, tree,
// weights). The model is named after the file without ".pkl".
Model load_model_pkl(const std::string& path);

// As load_model_pkl, from `size` bytes at `data`; the model is called `name`.
Model load_model_pkl_buffer(const void* data, size_t size, const std::string& name);

}  // namespace mvfit::io
