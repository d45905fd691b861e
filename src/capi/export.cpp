// C shim for mvfit/export.h (meshes, overlays): argument checks, then the io
// writers. The glTF take is in export_glb.cpp, BVH and points in export_take.cpp.
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "capi/guard.hpp"
#include "capi/handles.hpp"
#include "io/results/image_io.hpp"
#include "io/results/mesh_writer.hpp"
#include "io/results/overlay.hpp"
#include "mvfit/export.h"

static_assert(offsetof(mvfit_overlay_options, background) == 16, "mvfit_overlay_options layout");
static_assert(sizeof(mvfit_overlay_options) == 64, "mvfit_overlay_options layout");
static_assert(offsetof(mvfit_overlay_options, mesh_color) == 40, "mvfit_overlay_options layout");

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
