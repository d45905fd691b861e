// The embedded default body model: MakeHuman's CC0 body converted to SMPL's
// format by tools/makehuman (data/makehuman/makehuman.npz, compiled into the
// library; docs/model.md). Nothing is read from disk.
#pragma once

#include <cstddef>
#include <utility>

#include "core/model/model.hpp"

namespace mvfit::io {

// The default model, loaded from the embedded bytes once per process (thread-safe)
// and kept for the process's life. Its name is "makehuman".
const Model& default_model();

// The embedded .npz itself (for tests and tools that want the file's bytes).
std::pair<const void*, size_t> default_model_npz();

}  // namespace mvfit::io
