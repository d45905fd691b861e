#include "io/npz/default_model.hpp"

#include "io/npz/npz.hpp"

namespace mvfit::io {

const Model& default_model() {
  static const Model model = [] {
    const auto [data, size] = default_model_npz();
    return load_model_npz_buffer(data, size, "makehuman");
  }();
  return model;
}

}  // namespace mvfit::io
