// The opaque C handles of the camera area, so other shim files (triangulate,
// fitter) can reach the core objects behind them.
#pragma once

#include "capi/guard.hpp"
#include "core/camera/rig.hpp"
#include "core/triangulate/triangulate.hpp"
#include "mvfit/camera.h"
#include "mvfit/triangulate.h"

struct mvfit_rig {
  mvfit::Rig rig;
};

struct mvfit_triangulator {
  explicit mvfit_triangulator(const mvfit::Rig& rig, const mvfit::TriangulateOptions& o)
      : tri(rig, o) {}
  mvfit::Triangulator tri;
};

namespace mvfit::capi {

// C options -> core options (validates version and values; throws Error).
mvfit::TriangulateOptions to_core(const mvfit_triangulate_options* options);

// Checks a rig handle and returns its core rig.
inline const mvfit::Rig& rig_of(const mvfit_rig* rig) {
  MVFIT_CHECK_NOT_NULL(rig);
  return rig->rig;
}

}  // namespace mvfit::capi
