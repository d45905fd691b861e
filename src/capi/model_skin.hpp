// What the C shims of the .glb writers share (export_glb.cpp, export_scene.cpp):
// the skin of a model with a shape baked in, and mvfit_glb_options read.
#pragma once

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "capi/conventions.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "core/model/kinematics.hpp"
#include "io/results/glb_writer.hpp"
#include "mvfit/export.h"

namespace mvfit::capi {

// The skin of a model with a shape baked in (rest pose: zero pose, no
// translation) and its first num_expression expression directions, owning its arrays.
struct ModelSkin {
  std::vector<double> vertices, joints, expression;
  std::vector<int32_t> faces, parents;
  mvfit::io::SkinData data;

  ModelSkin(const mvfit_model* model, const double* betas, size_t num_betas, size_t num_expression = 0) {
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
    MVFIT_CHECK_ARG(num_expression <= static_cast<size_t>(m.num_expression()),
                    "num_expression exceeds the model's expression directions");
    // exprdirs is 3V x E row-major; the skin wants each direction's V x 3 together.
    const size_t n3 = 3 * static_cast<size_t>(m.num_vertices());
    expression.resize(num_expression * n3);
    for (size_t e = 0; e < num_expression; ++e)
      for (size_t r = 0; r < n3; ++r) expression[e * n3 + r] = m.exprdirs(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e));
    data.expression_dirs = num_expression ? expression.data() : nullptr;
    data.num_expression = static_cast<int>(num_expression);
  }
};

// The bytes of mvfit_glb_options a struct of `version` has (1: no num_expression).
inline size_t glb_options_size(unsigned int version) {
  return version >= 2 ? sizeof(mvfit_glb_options) : offsetof(mvfit_glb_options, num_expression);
}

// NULL: the defaults; version 1 .. MVFIT_GLB_OPTIONS_VERSION, a version 1
// struct read without its (absent) num_expression.
inline mvfit::io::GlbOptions glb_opts(const mvfit_glb_options* opts) {
  mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
  if (opts) {
    check_version(opts->version, MVFIT_GLB_OPTIONS_VERSION, "mvfit_glb_options");
    std::memcpy(&o, opts, glb_options_size(opts->version));
  }
  MVFIT_CHECK_ARG(o.num_expression <= 10000, "num_expression must be 0 to 10000");
  mvfit::io::GlbOptions go;
  go.z_up = o.z_up != 0;
  go.fps = o.fps;
  go.num_expression = static_cast<int>(o.num_expression);
  return go;
}

// The one-shot writers and the scene take no expression values.
inline mvfit::io::GlbOptions glb_opts_no_expression(const mvfit_glb_options* opts) {
  const mvfit::io::GlbOptions go = glb_opts(opts);
  MVFIT_CHECK_ARG(go.num_expression == 0,
                  "num_expression > 0 needs the expression values: use mvfit_glb_writer_new and "
                  "mvfit_glb_writer_add_frames");
  return go;
}

}  // namespace mvfit::capi
