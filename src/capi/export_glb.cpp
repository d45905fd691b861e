// C shim for the glTF take of mvfit/export.h: one-shot (a skin or a model) and
// the streaming writer of a model's take.
#include <cmath>
#include <cstring>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "capi/conventions.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/model_skin.hpp"
#include "io/results/glb_writer.hpp"
#include "mvfit/export.h"

static_assert(sizeof(mvfit_glb_options) == 24, "mvfit_glb_options layout");
static_assert(offsetof(mvfit_glb_options, fps) == 8, "mvfit_glb_options layout");
static_assert(offsetof(mvfit_glb_options, num_expression) == 16, "mvfit_glb_options layout (version 1 ends here)");
static_assert(offsetof(mvfit_skin, num_vertices) == 6 * sizeof(void*), "mvfit_skin layout");

struct mvfit_glb_writer {
  std::unique_ptr<mvfit::io::GlbStreamWriter> writer;
  mvfit_model model;  // a reference to the caller's model, kept alive
  size_t num_expression = 0;
  bool finished = false;
};

using mvfit::capi::glb_opts;
using mvfit::capi::ModelSkin;

namespace {

mvfit::io::SkinData skin_data(const mvfit_skin* skin) {
  MVFIT_CHECK_NOT_NULL(skin);
  MVFIT_CHECK_ARG(skin->reserved_ == 0, "skin->reserved_ must be 0");
  mvfit::io::SkinData s;
  s.rest_vertices = skin->rest_vertices;
  s.faces = skin->faces;
  s.weights = skin->weights;
  s.rest_joints = skin->rest_joints;
  s.parents = skin->parents;
  s.num_vertices = skin->num_vertices;
  s.num_faces = skin->num_faces;
  s.num_joints = static_cast<int>(skin->num_joints);
  if (skin->joint_names)
    for (uint32_t k = 0; k < skin->num_joints; ++k) {
      MVFIT_CHECK_ARG(skin->joint_names[k], "skin->joint_names entries must not be NULL");
      s.joint_names.emplace_back(skin->joint_names[k]);
    }
  return s;
}

void glb_new(mvfit_glb_writer** out, const char* path, const mvfit_model* model, const mvfit_glb_options* opts) {
  MVFIT_CHECK_NOT_NULL(out);
  *out = nullptr;
  MVFIT_CHECK_NOT_NULL(path);
  const mvfit::Model& m = mvfit::capi::model_of(model);
  const mvfit::io::GlbOptions go = glb_opts(opts);
  auto w = std::make_unique<mvfit_glb_writer>();
  w->model = *model;
  w->num_expression = static_cast<size_t>(go.num_expression);
  MVFIT_CHECK_ARG(w->num_expression <= static_cast<size_t>(m.num_expression()),
                  "num_expression (" + std::to_string(w->num_expression) + ") exceeds the model's " +
                      std::to_string(m.num_expression()) + " expression directions");
  w->writer = std::make_unique<mvfit::io::GlbStreamWriter>(path, static_cast<int>(m.parents.size()), go);
  *out = w.release();
}

void glb_add(mvfit_glb_writer* writer, const double* poses, const double* trans, const double* expressions,
             size_t num_frames) {
  MVFIT_CHECK_NOT_NULL(writer);
  MVFIT_CHECK_ARG(!writer->finished, "the writer is finished");
  MVFIT_CHECK_ARG(num_frames == 0 || (poses && trans), "poses and trans must not be NULL");
  MVFIT_CHECK_ARG(num_frames < (size_t{1} << 31), "the take is too long for one .glb (4 GiB)");
  writer->writer->add(poses, trans, static_cast<int64_t>(num_frames), expressions);
}

}  // namespace

extern "C" {

int mvfit_glb_options_init(mvfit_glb_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    mvfit::capi::check_version(version, MVFIT_GLB_OPTIONS_VERSION, "mvfit_glb_options");
    mvfit_glb_options d = MVFIT_GLB_OPTIONS_INIT;
    d.version = version;
    std::memcpy(opts, &d, mvfit::capi::glb_options_size(version));
  });
}

int mvfit_glb_write(const char* path, const mvfit_skin* skin, const double* poses, const double* trans,
                    uint32_t num_frames, const mvfit_glb_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(path);
    const mvfit::io::SkinData s = skin_data(skin);
    MVFIT_CHECK_NOT_NULL(poses);
    MVFIT_CHECK_NOT_NULL(trans);
    mvfit::io::write_glb(path, s, poses, trans, num_frames, mvfit::capi::glb_opts_no_expression(opts));
  });
}

int mvfit_glb_write_model(const char* path, const mvfit_model* model, const double* betas, size_t num_betas,
                          const double* poses, const double* trans, uint32_t num_frames,
                          const mvfit_glb_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    const ModelSkin skin(model, betas, num_betas);
    MVFIT_CHECK_NOT_NULL(path);
    MVFIT_CHECK_NOT_NULL(poses);
    MVFIT_CHECK_NOT_NULL(trans);
    mvfit::io::write_glb(path, skin.data, poses, trans, num_frames, mvfit::capi::glb_opts_no_expression(opts));
  });
}

int mvfit_glb_writer_new(mvfit_glb_writer** out, const char* path, const mvfit_model* model,
                         const mvfit_glb_options* opts) {
  return mvfit::capi::guard(__func__, [&] { glb_new(out, path, model, opts); });
}

int mvfit_glb_writer_add(mvfit_glb_writer* writer, const double* poses, const double* trans, size_t num_frames) {
  return mvfit::capi::guard(__func__, [&] { glb_add(writer, poses, trans, nullptr, num_frames); });
}

int mvfit_glb_writer_add_frames(mvfit_glb_writer* writer, const double* poses, const double* trans,
                                const double* expressions, size_t num_frames) {
  return mvfit::capi::guard(__func__, [&] { glb_add(writer, poses, trans, expressions, num_frames); });
}

int mvfit_glb_writer_finish(mvfit_glb_writer* writer, const double* betas, size_t num_betas) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(writer);
    MVFIT_CHECK_ARG(!writer->finished, "the writer is already finished");
    for (size_t i = 0; betas && i < num_betas; ++i)
      if (!std::isfinite(betas[i])) mvfit::fail(mvfit::Errc::nonfinite, "betas[" + std::to_string(i) + "] is not finite");
    const ModelSkin skin(&writer->model, betas, num_betas, writer->num_expression);
    writer->writer->finish(skin.data);
    writer->finished = true;
  });
}

void mvfit_glb_writer_free(mvfit_glb_writer* writer) { delete writer; }

}  // extern "C"
