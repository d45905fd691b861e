// C shim for mvfit/model.h: argument checks, handle management, buffers.
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "core/model/kinematics.hpp"
#include "io/npz/default_model.hpp"
#include "io/npz/npz.hpp"
#include "io/pkl/model_pkl.hpp"
#include "mvfit/model.h"

static_assert(sizeof(mvfit_model_info) == 88, "mvfit_model_info layout");
static_assert(offsetof(mvfit_model_info, rest_height) == 32, "mvfit_model_info layout");
static_assert(offsetof(mvfit_model_info, rest_max) == 64, "mvfit_model_info layout");

namespace {

using mvfit::capi::guard;
using mvfit::capi::model_of;

// A count query returns the count, or the (negative) error code.
template <class F>
int count(const char* fn, const mvfit_model* m, F&& get) {
  int n = 0;
  const int rc = guard(fn, [&] { n = get(model_of(m)); });
  return rc != MVFIT_OK ? rc : n;
}

void check_finite(const double* p, size_t n, const char* what) {
  for (size_t k = 0; k < n; ++k)
    if (!std::isfinite(p[k]))
      mvfit::fail(mvfit::Errc::nonfinite,
                  std::string(what) + "[" + std::to_string(k) + "] is not finite");
}

const mvfit::Model& landmark_checked(const mvfit_model* m, int32_t index) {
  const mvfit::Model& model = model_of(m);
  if (index < 0 || index >= model.num_landmarks())
    mvfit::fail(mvfit::Errc::inval, "landmark index " + std::to_string(index) +
                                        " out of range (the model has " +
                                        std::to_string(model.num_landmarks()) + " landmarks)");
  return model;
}

}  // namespace

extern "C" {

int mvfit_model_load(mvfit_model** out, const char* path) {
  return guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    MVFIT_CHECK_NOT_NULL(path);
    // By content, not by name: a pickle starts with PROTO (0x80), an .npz with "PK".
    auto model = std::make_shared<const mvfit::Model>(mvfit::io::is_pickle_file(path)
                                                          ? mvfit::io::load_model_pkl(path)
                                                          : mvfit::io::load_model_npz(path));
    *out = new mvfit_model{std::move(model)};
  });
}

int mvfit_model_new_default(mvfit_model** out) {
  return guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out);
    *out = nullptr;
    // The default lives for the whole process: a non-owning shared_ptr.
    const mvfit::Model& m = mvfit::io::default_model();
    *out = new mvfit_model{std::shared_ptr<const mvfit::Model>(&m, [](const mvfit::Model*) {})};
  });
}

void mvfit_model_free(mvfit_model* model) { delete model; }

int mvfit_model_num_vertices(const mvfit_model* m) {
  return count(__func__, m, [](const mvfit::Model& x) { return x.num_vertices(); });
}
int mvfit_model_num_faces(const mvfit_model* m) {
  return count(__func__, m, [](const mvfit::Model& x) { return x.num_faces(); });
}
int mvfit_model_num_joints(const mvfit_model* m) {
  return count(__func__, m, [](const mvfit::Model& x) { return x.num_joints(); });
}
int mvfit_model_num_betas(const mvfit_model* m) {
  return count(__func__, m, [](const mvfit::Model& x) { return x.num_betas(); });
}
int mvfit_model_num_landmarks(const mvfit_model* m) {
  return count(__func__, m, [](const mvfit::Model& x) { return x.num_landmarks(); });
}

int mvfit_model_num_expression(size_t* out, const mvfit_model* m) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(out);
    *out = static_cast<size_t>(model.num_expression());
  });
}

int mvfit_model_get_info(const mvfit_model* m, mvfit_model_info* out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(out);
    if (out->version != MVFIT_MODEL_INFO_VERSION)
      mvfit::fail(mvfit::Errc::version, "mvfit_model_info version " + std::to_string(out->version) +
                                            " is not supported (expected " +
                                            std::to_string(MVFIT_MODEL_INFO_VERSION) + ")");
    mvfit_model_info info = MVFIT_MODEL_INFO_INIT;
    info.num_vertices = model.num_vertices();
    info.num_faces = model.num_faces();
    info.num_joints = model.num_joints();
    info.num_betas = model.num_betas();
    info.num_landmarks = model.num_landmarks();
    info.num_pose_params = model.num_pose_params();
    info.has_pose_correctives = model.posedirs.size() > 0 ? 1 : 0;
    for (int c = 0; c < 3; ++c) {
      info.rest_min[c] = model.v_template.col(c).minCoeff();
      info.rest_max[c] = model.v_template.col(c).maxCoeff();
    }
    info.rest_height = info.rest_max[1] - info.rest_min[1];
    *out = info;
  });
}

int mvfit_model_name(const mvfit_model* m, const char** out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(out);
    *out = model.name.c_str();
  });
}

int mvfit_model_faces(const mvfit_model* m, int32_t* faces_out, size_t capacity,
                      size_t* count_out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_ARG(faces_out != nullptr || capacity == 0,
                    "faces_out must not be NULL when capacity > 0");
    const size_t nf = size_t(model.num_faces());
    if (count_out) *count_out = nf;
    if (faces_out == nullptr) return;  // count query
    if (capacity < 3 * nf)
      mvfit::fail(mvfit::Errc::bufsize, "faces_out holds " + std::to_string(capacity) +
                                            " values, " + std::to_string(3 * nf) + " needed");
    std::memcpy(faces_out, model.faces.data(), 3 * nf * sizeof(int32_t));
  });
}

int mvfit_model_parents(const mvfit_model* m, int32_t* parents_out, size_t capacity) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(parents_out);
    const size_t nj = size_t(model.num_joints());
    if (capacity < nj)
      mvfit::fail(mvfit::Errc::bufsize, "parents_out holds " + std::to_string(capacity) + " values, " +
                                            std::to_string(nj) + " needed");
    for (size_t k = 0; k < nj; ++k) parents_out[k] = model.parents[k];
  });
}

int mvfit_model_joint_parents(int32_t* out, size_t capacity, size_t* out_count, const mvfit_model* m) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    const size_t nj = size_t(model.num_joints());
    if (out_count) *out_count = nj;
    if (!out && capacity == 0) return;
    MVFIT_CHECK_ARG(out != nullptr, "out must not be NULL when capacity > 0");
    if (capacity < nj)
      mvfit::fail(mvfit::Errc::bufsize, "out holds " + std::to_string(capacity) + " joints, " +
                                            std::to_string(nj) + " needed");
    for (size_t k = 0; k < nj; ++k) out[k] = model.parents[k];
  });
}

int mvfit_model_joint_name(const mvfit_model* m, int32_t joint, const char** out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(out);
    MVFIT_CHECK_ARG(joint >= 0 && joint < model.num_joints(),
                    "joint " + std::to_string(joint) + " out of range 0.." +
                        std::to_string(model.num_joints() - 1));
    *out = model.joint_names[size_t(joint)].c_str();
  });
}

int mvfit_model_joint_find(const mvfit_model* m, const char* name, int32_t* index_out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(name);
    MVFIT_CHECK_NOT_NULL(index_out);
    const int k = model.find_joint(name);
    if (k < 0) mvfit::fail(mvfit::Errc::notfound, std::string("no joint named '") + name + "'");
    *index_out = k;
  });
}

int mvfit_model_landmark_find(const mvfit_model* m, const char* name, int32_t* index_out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(name);
    MVFIT_CHECK_NOT_NULL(index_out);
    const int k = model.find_landmark(name);
    if (k < 0)
      mvfit::fail(mvfit::Errc::notfound, "model '" + model.name + "' has no landmark named '" +
                                             name + "'");
    *index_out = k;
  });
}

int mvfit_model_landmark_name(const mvfit_model* m, int32_t index, const char** out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = landmark_checked(m, index);
    MVFIT_CHECK_NOT_NULL(out);
    *out = model.landmark_names[size_t(index)].c_str();
  });
}

int mvfit_model_landmark_vertex(const mvfit_model* m, int32_t index, int32_t* vertex_out) {
  return guard(__func__, [&] {
    const mvfit::Model& model = landmark_checked(m, index);
    MVFIT_CHECK_NOT_NULL(vertex_out);
    *vertex_out = model.landmark_vertices[size_t(index)];
  });
}

int mvfit_model_landmark_triangle(int32_t out_vertices[3], double out_weights[3], const mvfit_model* m,
                                  size_t index) {
  return guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(out_vertices);
    MVFIT_CHECK_NOT_NULL(out_weights);
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_ARG(index < size_t(model.num_landmarks()),
                    "landmark index " + std::to_string(index) + " out of range (the model has " +
                        std::to_string(model.num_landmarks()) + " landmarks)");
    std::array<int, 3> tri;
    std::array<double, 3> w;
    model.landmark_triangle(int(index), tri, w);
    for (size_t c = 0; c < 3; ++c) {
      out_vertices[c] = tri[c];
      out_weights[c] = w[c];
    }
  });
}

int mvfit_model_forward(const mvfit_model* m, const double* betas, size_t num_betas,
                        const double* pose, const double* trans, double* vertices_out,
                        size_t vertices_capacity, double* joints_out, size_t joints_capacity) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_ARG(num_betas <= size_t(model.num_betas()),
                    "num_betas " + std::to_string(num_betas) + " exceeds the model's " +
                        std::to_string(model.num_betas()));
    MVFIT_CHECK_ARG(betas != nullptr || num_betas == 0, "betas must not be NULL when num_betas > 0");
    const size_t nv = 3 * size_t(model.num_vertices());
    if (vertices_out && vertices_capacity < nv)
      mvfit::fail(mvfit::Errc::bufsize, "vertices_out holds " + std::to_string(vertices_capacity) +
                                            " doubles, " + std::to_string(nv) + " needed");
    const size_t npp = size_t(model.num_pose_params());
    if (joints_out && joints_capacity < npp)
      mvfit::fail(mvfit::Errc::bufsize, "joints_out holds " + std::to_string(joints_capacity) +
                                            " doubles, " + std::to_string(npp) + " needed");
    if (betas) check_finite(betas, num_betas, "betas");
    if (pose) check_finite(pose, npp, "pose");
    if (trans) check_finite(trans, 3, "trans");
    if (!vertices_out && !joints_out) return;
    mvfit::forward(model, betas, int(num_betas), pose, trans, vertices_out, joints_out);
  });
}

int mvfit_model_forward_expression(double* out_vertices, size_t vertices_capacity, double* out_joints,
                                   size_t joints_capacity, const mvfit_model* m, const double* betas,
                                   size_t num_betas, const double* expression, size_t num_expression,
                                   const double* pose, const double* trans) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_ARG(num_betas <= size_t(model.num_betas()),
                    "num_betas " + std::to_string(num_betas) + " exceeds the model's " +
                        std::to_string(model.num_betas()));
    MVFIT_CHECK_ARG(num_expression <= size_t(model.num_expression()),
                    "num_expression " + std::to_string(num_expression) + " exceeds the model's " +
                        std::to_string(model.num_expression()));
    MVFIT_CHECK_ARG(betas != nullptr || num_betas == 0, "betas must not be NULL when num_betas > 0");
    MVFIT_CHECK_ARG(expression != nullptr || num_expression == 0,
                    "expression must not be NULL when num_expression > 0");
    const size_t nv = size_t(model.num_vertices()), nj = size_t(model.num_joints());
    if (out_vertices && vertices_capacity < nv)
      mvfit::fail(mvfit::Errc::bufsize, "out_vertices holds " + std::to_string(vertices_capacity) +
                                            " vertices, " + std::to_string(nv) + " needed");
    if (out_joints && joints_capacity < nj)
      mvfit::fail(mvfit::Errc::bufsize, "out_joints holds " + std::to_string(joints_capacity) + " joints, " +
                                            std::to_string(nj) + " needed");
    if (betas) check_finite(betas, num_betas, "betas");
    if (expression) check_finite(expression, num_expression, "expression");
    if (pose) check_finite(pose, 3 * nj, "pose");
    if (trans) check_finite(trans, 3, "trans");
    if (!out_vertices && !out_joints) return;
    mvfit::forward(model, betas, int(num_betas), pose, trans, out_vertices, out_joints, expression,
                   int(num_expression));
  });
}

int mvfit_model_save_npz(const mvfit_model* m, const char* path) {
  return guard(__func__, [&] {
    const mvfit::Model& model = model_of(m);
    MVFIT_CHECK_NOT_NULL(path);
    mvfit::io::save_model_npz(model, path);
  });
}

}  // extern "C"
