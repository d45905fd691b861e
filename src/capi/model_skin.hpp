// What the C shims of the .glb writers share (export_glb.cpp, export_scene.cpp):
// the skin of a model with a shape baked in, and mvfit_glb_options read.
#pragma once

#include <string>
#include <vector>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "core/model/kinematics.hpp"
#include "io/results/glb_writer.hpp"
#include "mvfit/export.h"

namespace mvfit::capi {

// The skin of a model with a shape baked in (rest pose: zero pose, no
// translation), owning its arrays.
struct ModelSkin {
  std::vector<double> vertices, joints;
  std::vector<int32_t> faces, parents;
  mvfit::io::SkinData data;

  ModelSkin(const mvfit_model* model, const double* betas, size_t num_betas) {
    const mvfit::Model& m = model_of(model);
    MVFIT_CHECK_ARG(num_betas <= static_cast<size_t>(m.num_betas()), "num_betas exceeds the model's shape directions");
    MVFIT_CHECK_ARG(num_betas == 0 || betas, "betas must not be NULL");
    std::vector<double> b(m.num_betas(), 0.0);
    for (size_t i = 0; i < num_betas; ++i) b[i] = betas[i];
    vertices.resize(3 * m.num_vertices());
    joints.resize(static_cast<size_t>(m.num_pose_params()));
    mvfit::forward(m, b.data(), m.num_betas(), nullptr, nullptr, vertices.data(), joints.data());
    faces.assign(m.faces.data(), m.faces.data() + m.faces.size());
    parents.assign(m.parents.begin(), m.parents.end());
    data.rest_vertices = vertices.data();
    data.faces = faces.data();
    data.weights = m.weights.data();
    data.rest_joints = joints.data();
    data.parents = parents.data();
    data.joint_names = m.joint_names;
    data.num_vertices = m.num_vertices();
    data.num_faces = m.num_faces();
    data.num_joints = static_cast<int>(m.parents.size());
  }
};

// NULL: the defaults. Only version 1 exists, so any other is unknown.
inline mvfit::io::GlbOptions glb_opts(const mvfit_glb_options* opts) {
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  if (opts) {
    if (opts->version != MVFIT_GLB_OPTIONS_VERSION)
      mvfit::fail(mvfit::Errc::version, "unknown mvfit_glb_options version " + std::to_string(opts->version));
    o = *opts;
  }
  mvfit::io::GlbOptions go;
  go.z_up = o.z_up != 0;
  go.fps = o.fps;
  return go;
}

}  // namespace mvfit::capi
