#include "io/results/overlay.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/error.hpp"

namespace mvfit::io {
namespace {

struct Rgb {
  double r, g, b;
};

void blend(Image& img, int x, int y, Rgb c, double a) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  uint8_t* p = img.at(x, y);
  p[0] = static_cast<uint8_t>(std::lround(p[0] * (1 - a) + c.r * a));
  p[1] = static_cast<uint8_t>(std::lround(p[1] * (1 - a) + c.g * a));
  p[2] = static_cast<uint8_t>(std::lround(p[2] * (1 - a) + c.b * a));
}

void disc(Image& img, double cx, double cy, double r, Rgb c, double a, bool hollow = false) {
  for (int y = int(std::floor(cy - r)); y <= int(std::ceil(cy + r)); ++y)
    for (int x = int(std::floor(cx - r)); x <= int(std::ceil(cx + r)); ++x) {
      double d = std::hypot(x - cx, y - cy);
      if (d <= r && (!hollow || d >= r - std::max(1.5, r * 0.35))) blend(img, x, y, c, a);
    }
}

void line(Image& img, double x0, double y0, double x1, double y1, double w, Rgb c, double a) {
  double len = std::hypot(x1 - x0, y1 - y0);
  if (!std::isfinite(len) || len > 1e5) return;
  // Pixels within w/2 of the segment, scanned over its bounding box.
  double h = w / 2;
  int xa = int(std::floor(std::min(x0, x1) - h)), xb = int(std::ceil(std::max(x0, x1) + h));
  int ya = int(std::floor(std::min(y0, y1) - h)), yb = int(std::ceil(std::max(y0, y1) + h));
  xa = std::max(xa, 0); ya = std::max(ya, 0);
  xb = std::min(xb, img.width - 1); yb = std::min(yb, img.height - 1);
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      double t = len > 0 ? ((x - x0) * (x1 - x0) + (y - y0) * (y1 - y0)) / (len * len) : 0;
      t = std::clamp(t, 0.0, 1.0);
      if (std::hypot(x - (x0 + t * (x1 - x0)), y - (y0 + t * (y1 - y0))) <= h) blend(img, x, y, c, a);
    }
}

// Z-buffered, flat-shaded triangles into a mesh layer, then composited.
void fill_mesh(Image& img, const OverlayInput& in, double opacity, const Rgb& base) {
  const int W = img.width, H = img.height;
  std::vector<float> depth(static_cast<size_t>(W) * H, std::numeric_limits<float>::infinity());
  std::vector<float> shade(static_cast<size_t>(W) * H, -1.f);
  for (int64_t f = 0; f < in.num_faces; ++f) {
    const int32_t* t = in.faces + 3 * f;
    Eigen::Vector3d P[3];
    double u[3], v[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      P[k] = Eigen::Vector3d(in.cam_points + 3 * t[k]);
      u[k] = in.pixels[2 * t[k]];
      v[k] = in.pixels[2 * t[k] + 1];
      ok = ok && P[k].z() > 1e-6 && std::isfinite(u[k]) && std::isfinite(v[k]);
    }
    if (!ok) continue;
    Eigen::Vector3d n = (P[1] - P[0]).cross(P[2] - P[0]);
    if (n.norm() <= 0) continue;
    Eigen::Vector3d view = -(P[0] + P[1] + P[2]).normalized();
    // Headlight shading: surfaces facing the camera are bright; |.| so the
    // result does not depend on the faces' winding.
    float s = static_cast<float>(0.25 + 0.75 * std::abs(n.normalized().dot(view)));
    double area = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
    if (std::abs(area) < 1e-12) continue;
    int x0 = std::max(0, int(std::floor(std::min({u[0], u[1], u[2]}))));
    int x1 = std::min(W - 1, int(std::ceil(std::max({u[0], u[1], u[2]}))));
    int y0 = std::max(0, int(std::floor(std::min({v[0], v[1], v[2]}))));
    int y1 = std::min(H - 1, int(std::ceil(std::max({v[0], v[1], v[2]}))));
    if (x0 > x1 || y0 > y1 || (x1 - x0) > W || (y1 - y0) > H) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        double px = x + 0.5, py = y + 0.5;
        double b0 = ((u[1] - px) * (v[2] - py) - (u[2] - px) * (v[1] - py)) / area;
        double b1 = ((u[2] - px) * (v[0] - py) - (u[0] - px) * (v[2] - py)) / area;
        double b2 = 1 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        float z = static_cast<float>(b0 * P[0].z() + b1 * P[1].z() + b2 * P[2].z());
        size_t i = static_cast<size_t>(y) * W + x;
        if (z < depth[i]) {
          depth[i] = z;
          shade[i] = s;
        }
      }
  }
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float s = shade[static_cast<size_t>(y) * W + x];
      if (s >= 0) blend(img, x, y, Rgb{base.r * s, base.g * s, base.b * s}, opacity);
    }
}

void wire_mesh(Image& img, const OverlayInput& in, double opacity, const Rgb& base) {
  for (int64_t f = 0; f < in.num_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      int a = in.faces[3 * f + k], b = in.faces[3 * f + (k + 1) % 3];
      if (a > b) continue;  // each shared edge once
      if (in.cam_points[3 * a + 2] <= 1e-6 || in.cam_points[3 * b + 2] <= 1e-6) continue;
      line(img, in.pixels[2 * a], in.pixels[2 * a + 1], in.pixels[2 * b], in.pixels[2 * b + 1], 1.0, base, opacity);
    }
}

}  // namespace

void draw_overlay(Image& img, const OverlayInput& in, const OverlayStyle& st) {
  if (in.num_vertices > 0 && (!in.pixels || !in.cam_points))
    fail(Errc::inval, "pixels and cam_points must not be NULL");
  if (in.num_faces > 0 && !in.faces) fail(Errc::inval, "faces must not be NULL");
  for (int64_t i = 0; i < 3 * in.num_faces; ++i)
    if (in.faces[i] < 0 || in.faces[i] >= in.num_vertices)
      fail(Errc::inval, "face " + std::to_string(i / 3) + " refers to a vertex out of range");
  if (in.num_keypoints > 0 && !in.keypoints) fail(Errc::inval, "keypoints must not be NULL");
  if (in.num_edges > 0 && !in.edges) fail(Errc::inval, "edges must not be NULL");
  for (int64_t i = 0; i < 2 * in.num_edges; ++i)
    if (in.edges[i] < 0 || in.edges[i] >= in.num_keypoints)
      fail(Errc::inval, "edge " + std::to_string(i / 2) + " refers to a keypoint out of range");
  const double opacity = std::clamp(st.mesh_opacity, 0.0, 1.0);
  const Rgb base{255 * st.mesh_rgb[0], 255 * st.mesh_rgb[1], 255 * st.mesh_rgb[2]};
  if (st.wireframe)
    wire_mesh(img, in, opacity, base);
  else
    fill_mesh(img, in, opacity, base);

  // Marker sizes follow the image size so 4K and VGA overlays both read well.
  const double r = std::max(2.5, std::min(img.width, img.height) / 160.0);
  const double* k = in.keypoints;
  auto good = [&](int i) { return k[3 * i + 2] >= st.min_confidence && std::isfinite(k[3 * i]); };
  for (int64_t e = 0; e < in.num_edges; ++e) {
    int a = in.edges[2 * e], b = in.edges[2 * e + 1];
    if (good(a) && good(b))
      line(img, k[3 * a], k[3 * a + 1], k[3 * b], k[3 * b + 1], r * 0.6, Rgb{40, 220, 60}, 0.9);
  }
  for (int64_t i = 0; i < in.num_keypoints; ++i) {
    double c = k[3 * i + 2];
    if (!(c > 0) || !std::isfinite(k[3 * i]) || !std::isfinite(k[3 * i + 1])) continue;
    if (c >= st.min_confidence)
      disc(img, k[3 * i], k[3 * i + 1], r, Rgb{255, 230, 40}, 0.95);
    else
      disc(img, k[3 * i], k[3 * i + 1], r, Rgb{255, 60, 40}, 0.95, true);
  }
  if (in.fitted)
    for (int64_t i = 0; i < in.num_keypoints; ++i) {
      double u = in.fitted[2 * i], v = in.fitted[2 * i + 1];
      if (!std::isfinite(u) || !std::isfinite(v)) continue;
      line(img, u - r, v - r, u + r, v + r, r * 0.4, Rgb{255, 40, 200}, 0.95);
      line(img, u - r, v + r, u + r, v - r, r * 0.4, Rgb{255, 40, 200}, 0.95);
    }
}

}  // namespace mvfit::io
