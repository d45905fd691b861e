// RAII and error checks for the public C API, as the benchmark uses it.
#pragma once

#include <mvfit/mvfit.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace shelf {

// Throws std::runtime_error(context + mvfit's message) when rc != 0.
inline void check(int rc, const std::string& context) {
  if (rc != 0)
    throw std::runtime_error(context + ": " + mvfit_error_last()->message + " [" + mvfit_error_code_name(rc) + "]");
}

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const { F(p); }
};
template <class T, void (*F)(T*)>
using Handle = std::unique_ptr<T, Free<T, F>>;

using Model = Handle<mvfit_model, mvfit_model_free>;
using Rig = Handle<mvfit_rig, mvfit_rig_free>;
using LayoutH = Handle<mvfit_layout, mvfit_layout_free>;
using Sequence = Handle<mvfit_keypoint_sequence, mvfit_keypoint_sequence_free>;
using Truth = Handle<mvfit_truth, mvfit_truth_free>;
using Map = Handle<mvfit_joint_map, mvfit_joint_map_free>;
using Offsets = Handle<mvfit_offsets, mvfit_offsets_free>;
using Fitter = Handle<mvfit_fitter, mvfit_fitter_free>;
using Triangulator = Handle<mvfit_triangulator, mvfit_triangulator_free>;
using TakeH = Handle<mvfit_take, mvfit_take_free>;

// The body the benchmark fits: the embedded default when path is empty, else an
// SMPL-format .npz (`bench_shelf --model PATH`, to compare bodies on one layout).
inline Model open_model(const std::string& path) {
  mvfit_model* mp = nullptr;
  if (path.empty())
    check(mvfit_model_new_default(&mp), "default model");
  else
    check(mvfit_model_load(&mp, path.c_str()), path);
  return Model(mp);
}

}  // namespace shelf
