// The opaque fitter and result handles of include/mvfit/fit.h.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/camera/camera.hpp"
#include "core/fit/fitter.hpp"
#include "core/triangulate/triangulate.hpp"
#include "core/model/model.hpp"

struct mvfit_fit_result {
  std::shared_ptr<const mvfit::Model> model;  // keeps the model alive for vertices()
  mvfit::fit::FitResult r;
};

struct mvfit_fitter {
  std::shared_ptr<const mvfit::Model> model;
  std::unique_ptr<mvfit::fit::Fitter> fitter;
  // Triangulator for the last rig used (rebuilt when the cameras differ).
  std::unique_ptr<mvfit::Triangulator> tri;
  std::vector<mvfit::Camera> tri_cameras;
  std::unique_ptr<mvfit_fit_result> last;
};
