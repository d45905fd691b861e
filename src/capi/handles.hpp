// Definitions of the opaque C handles that several shim files share.
// A model handle holds a shared, immutable Model, so fitters and other handles
// created from it can keep it alive after the user frees the model handle.
#pragma once

#include <memory>
#include <string>

#include "core/common/error.hpp"
#include "core/model/model.hpp"

struct mvfit_model {
  std::shared_ptr<const mvfit::Model> model;
};

namespace mvfit::capi {

// The Model behind a handle; throws Error(inval) naming `what` if it is NULL.
inline const mvfit::Model& model_of(const mvfit_model* m, const char* what = "model") {
  if (m == nullptr || !m->model) fail(Errc::inval, std::string(what) + " must not be NULL");
  return *m->model;
}

}  // namespace mvfit::capi
