// C shim for the multi-person .glb scene of mvfit/export.h
// (mvfit_glb_scene_writer_*, 1.0 conventions).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "capi/conventions.hpp"
#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "capi/model_skin.hpp"
#include "io/results/glb_scene.hpp"
#include "mvfit/export.h"

struct mvfit_glb_scene_writer {
  std::unique_ptr<mvfit::io::GlbSceneWriter> writer;
  mvfit_model model;                             // a reference to the caller's model, kept alive
  std::map<int32_t, std::vector<double>> shapes;  // per person
  bool finished = false;
};

namespace {

void scene_new(mvfit_glb_scene_writer** out, const char* path, const mvfit_model* model,
               const mvfit_glb_options* opts) {
  MVFIT_CHECK_NOT_NULL(out);
  *out = nullptr;
  MVFIT_CHECK_NOT_NULL(path);
  const mvfit::Model& m = mvfit::capi::model_of(model);
  const mvfit::io::GlbOptions go = mvfit::capi::glb_opts_no_expression(opts);
  auto w = std::make_unique<mvfit_glb_scene_writer>();
  w->model = *model;
  w->writer = std::make_unique<mvfit::io::GlbSceneWriter>(path, static_cast<int>(m.parents.size()), go);
  *out = w.release();
}

void check_open(const mvfit_glb_scene_writer* w) {
  MVFIT_CHECK_NOT_NULL(w);
  MVFIT_CHECK_ARG(!w->finished, "the writer is finished");
}

}  // namespace

extern "C" {

int mvfit_glb_scene_writer_new(mvfit_glb_scene_writer** out, const char* path, const mvfit_model* model,
                               const mvfit_glb_options* opts) {
  return mvfit::capi::guard(__func__, [&] { scene_new(out, path, model, opts); });
}

int mvfit_glb_scene_writer_add(mvfit_glb_scene_writer* writer, int32_t person_id, size_t first_frame,
                               const double* poses, const double* trans, size_t num_frames) {
  return mvfit::capi::guard(__func__, [&] {
    check_open(writer);
    MVFIT_CHECK_ARG(num_frames == 0 || (poses && trans), "poses and trans must not be NULL");
    MVFIT_CHECK_ARG(first_frame < (size_t{1} << 31) && num_frames < (size_t{1} << 31),
                    "the take is too long for one .glb (4 GiB)");
    writer->writer->add(person_id, static_cast<int64_t>(first_frame), poses, trans,
                        static_cast<int64_t>(num_frames));
  });
}

int mvfit_glb_scene_writer_set_shape(mvfit_glb_scene_writer* writer, int32_t person_id, const double* betas,
                                     size_t num_betas) {
  return mvfit::capi::guard(__func__, [&] {
    check_open(writer);
    MVFIT_CHECK_ARG(person_id >= 0, "person ids must not be negative (" + std::to_string(person_id) + ")");
    const mvfit::Model& m = mvfit::capi::model_of(&writer->model);
    MVFIT_CHECK_ARG(num_betas <= static_cast<size_t>(m.num_betas()), "num_betas exceeds the model's shape directions");
    MVFIT_CHECK_ARG(num_betas == 0 || betas, "betas must not be NULL");
    mvfit::capi::require_finite(betas, num_betas, "betas");
    writer->shapes[person_id].assign(betas, betas + num_betas);
  });
}

int mvfit_glb_scene_writer_finish(mvfit_glb_scene_writer* writer) {
  return mvfit::capi::guard(__func__, [&] {
    check_open(writer);
    std::vector<std::unique_ptr<mvfit::capi::ModelSkin>> own;
    std::map<int32_t, mvfit::io::SkinData> skins;
    for (const auto& [id, b] : writer->shapes) {
      own.push_back(std::make_unique<mvfit::capi::ModelSkin>(&writer->model, b.data(), b.size()));
      skins[id] = own.back()->data;
    }
    writer->writer->finish(skins);
    writer->finished = true;
  });
}

void mvfit_glb_scene_writer_free(mvfit_glb_scene_writer* writer) { delete writer; }

}  // extern "C"
