// C shim for mvfit/export.h: argument checks, then the io writers.
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "core/model/kinematics.hpp"
#include "io/results/glb_writer.hpp"
#include "io/results/image_io.hpp"
#include "io/results/mesh_writer.hpp"
#include "io/results/overlay.hpp"
#include "mvfit/export.h"

static_assert(sizeof(mvfit_glb_options) == 16, "mvfit_glb_options layout");
static_assert(offsetof(mvfit_glb_options, fps) == 8, "mvfit_glb_options layout");
static_assert(offsetof(mvfit_overlay_options, background) == 16, "mvfit_overlay_options layout");
static_assert(sizeof(mvfit_overlay_options) == 64, "mvfit_overlay_options layout");
static_assert(offsetof(mvfit_overlay_options, mesh_color) == 40, "mvfit_overlay_options layout");
static_assert(offsetof(mvfit_skin, num_vertices) == 6 * sizeof(void*), "mvfit_skin layout");

namespace {

// mvfit_glb_write without the guard (throws), shared with mvfit_glb_write_model.
void glb_write(const char* path, const mvfit_skin* skin, const double* poses,
               const double* trans, uint32_t num_frames, const mvfit_glb_options* opts) {
  {
    MVFIT_CHECK_NOT_NULL(path);
    MVFIT_CHECK_NOT_NULL(skin);
    MVFIT_CHECK_NOT_NULL(poses);
    MVFIT_CHECK_NOT_NULL(trans);
    mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
    if (opts) {
      if (opts->version != MVFIT_GLB_OPTIONS_VERSION)
        mvfit::fail(mvfit::Errc::version,
                    "unknown mvfit_glb_options version " + std::to_string(opts->version));
      o = *opts;
    }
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
    mvfit::io::GlbOptions go;
    go.z_up = o.z_up != 0;
    go.fps = o.fps;
    mvfit::io::write_glb(path, s, poses, trans, num_frames, go);
  }
}

}  // namespace

extern "C" {

int mvfit_mesh_write(const char* path, int format, const double* vertices, uint32_t num_vertices,
                     const int32_t* faces, uint32_t num_faces) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(path);
    MVFIT_CHECK_ARG(format == MVFIT_MESH_OBJ || format == MVFIT_MESH_PLY,
                    "format must be MVFIT_MESH_OBJ or MVFIT_MESH_PLY");
    MVFIT_CHECK_ARG(num_vertices == 0 || vertices, "vertices must not be NULL");
    MVFIT_CHECK_ARG(num_faces == 0 || faces, "faces must not be NULL");
    mvfit::io::write_mesh(path, static_cast<mvfit::io::MeshFormat>(format), vertices, num_vertices,
                          faces, num_faces);
  });
}

int mvfit_glb_options_init(mvfit_glb_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    if (version != MVFIT_GLB_OPTIONS_VERSION)
      mvfit::fail(mvfit::Errc::version, "unknown mvfit_glb_options version " + std::to_string(version));
    *opts = mvfit_glb_options MVFIT_GLB_OPTIONS_INIT;
  });
}

int mvfit_glb_write(const char* path, const mvfit_skin* skin, const double* poses,
                    const double* trans, uint32_t num_frames, const mvfit_glb_options* opts) {
  return mvfit::capi::guard(__func__, [&] { glb_write(path, skin, poses, trans, num_frames, opts); });
}

int mvfit_glb_write_model(const char* path, const mvfit_model* model, const double* betas,
                          size_t num_betas, const double* poses, const double* trans,
                          uint32_t num_frames, const mvfit_glb_options* opts) {
  return mvfit::capi::guard(__func__, [&] {
    const mvfit::Model& m = mvfit::capi::model_of(model);
    MVFIT_CHECK_ARG(num_betas <= static_cast<size_t>(m.num_betas()),
                    "num_betas exceeds the model's shape directions");
    MVFIT_CHECK_ARG(num_betas == 0 || betas, "betas must not be NULL");
    std::vector<double> b(m.num_betas(), 0.0);
    for (size_t i = 0; i < num_betas; ++i) b[i] = betas[i];
    // Rest pose with the shape applied: zero pose, no translation.
    std::vector<double> v(3 * m.num_vertices()), j(static_cast<size_t>(m.num_pose_params()));
    mvfit::forward(m, b.data(), m.num_betas(), nullptr, nullptr, v.data(), j.data());
    std::vector<int32_t> faces(m.faces.data(), m.faces.data() + m.faces.size());
    std::vector<int32_t> parents(m.parents.begin(), m.parents.end());
    std::vector<const char*> cnames;
    for (const std::string& n : m.joint_names) cnames.push_back(n.c_str());
    mvfit_skin skin{};
    skin.rest_vertices = v.data();
    skin.faces = faces.data();
    skin.weights = m.weights.data();
    skin.rest_joints = j.data();
    skin.parents = parents.data();
    skin.joint_names = cnames.data();
    skin.num_vertices = static_cast<uint32_t>(m.num_vertices());
    skin.num_faces = static_cast<uint32_t>(m.num_faces());
    skin.num_joints = static_cast<uint32_t>(m.parents.size());
    glb_write(path, &skin, poses, trans, num_frames, opts);
  });
}

int mvfit_overlay_options_init(mvfit_overlay_options* opts, unsigned int version) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(opts);
    if (version < 1 || version > MVFIT_OVERLAY_OPTIONS_VERSION)
      mvfit::fail(mvfit::Errc::version,
                  "unknown mvfit_overlay_options version " + std::to_string(version));
    // Only the fields of that version: a version-1 caller's struct has no mesh_color.
    const mvfit_overlay_options d = MVFIT_OVERLAY_OPTIONS_INIT;
    std::memcpy(opts, &d, version >= 2 ? sizeof d : offsetof(mvfit_overlay_options, mesh_color));
    opts->version = version;
  });
}

int mvfit_overlay_write(const char* path, const mvfit_overlay_options* opts, const double* pixels,
                        const double* cam_points, uint32_t num_vertices, const int32_t* faces,
                        uint32_t num_faces, const double* keypoints, uint32_t num_keypoints,
                        const int32_t* edges, uint32_t num_edges, const double* fitted) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_NOT_NULL(path);
    mvfit_overlay_options o = MVFIT_OVERLAY_OPTIONS_INIT;
    if (opts) {
      if (opts->version < 1 || opts->version > MVFIT_OVERLAY_OPTIONS_VERSION)
        mvfit::fail(mvfit::Errc::version,
                    "unknown mvfit_overlay_options version " + std::to_string(opts->version));
      // Read only the fields of the caller's version; later ones keep their defaults.
      std::memcpy(&o, opts, opts->version >= 2 ? sizeof o : offsetof(mvfit_overlay_options, mesh_color));
    }
    MVFIT_CHECK_ARG(o.mesh_opacity >= 0.0 && o.mesh_opacity <= 1.0, "mesh_opacity must be in 0..1");
    MVFIT_CHECK_ARG(std::isfinite(o.min_confidence), "min_confidence must be finite");
    for (double c : o.mesh_color) MVFIT_CHECK_ARG(c >= 0 && c <= 1, "mesh_color components must be in 0..1");
    mvfit::io::Image canvas;
    if (o.background) {
      canvas = mvfit::io::read_image(o.background);
    } else {
      MVFIT_CHECK_ARG(o.width > 0 && o.height > 0 && o.width <= 16384 && o.height <= 16384,
                      "canvas width and height must be in 1..16384");
      canvas.width = static_cast<int>(o.width);
      canvas.height = static_cast<int>(o.height);
      canvas.rgb.assign(static_cast<size_t>(o.width) * o.height * 3, 40);  // dark grey
    }
    mvfit::io::OverlayInput in;
    in.pixels = pixels;
    in.cam_points = cam_points;
    in.num_vertices = num_vertices;
    in.faces = faces;
    in.num_faces = num_faces;
    in.keypoints = keypoints;
    in.fitted = fitted;
    in.num_keypoints = num_keypoints;
    in.edges = edges;
    in.num_edges = num_edges;
    mvfit::io::OverlayStyle st;
    st.wireframe = o.wireframe != 0;
    st.mesh_opacity = o.mesh_opacity;
    st.min_confidence = o.min_confidence;
    for (int c = 0; c < 3; ++c) st.mesh_rgb[c] = o.mesh_color[c];
    mvfit::io::draw_overlay(canvas, in, st);
    mvfit::io::write_png(path, canvas);
  });
}

}  // extern "C"
