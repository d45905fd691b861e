// A tiny z-buffer software rasterizer and PNG writer for pictures of meshes
// (docs/model*.png). Orthographic views, flat Lambert shading, a 5x7 bitmap
// font for panel labels. Header-only so tools can share it.
#pragma once

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace raster {

struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
  std::vector<float> depth;
  Image(int width, int height, uint8_t bg = 255)
      : w(width), h(height), rgb(static_cast<size_t>(width) * height * 3, bg),
        depth(static_cast<size_t>(width) * height, -std::numeric_limits<float>::infinity()) {}
  void set(int x, int y, uint8_t r, uint8_t g, uint8_t b) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    uint8_t* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
    p[0] = r;
    p[1] = g;
    p[2] = b;
  }
};

// A view: image x = dot(p, right), image y (up) = dot(p, up), depth = dot(p, toward viewer).
struct View {
  std::array<double, 3> right, up, toward;
};
inline View front_view() { return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }
// Seen from the person's right side: the person faces image right.
inline View side_view() { return {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}; }

inline double dot3(const std::array<double, 3>& a, const double* p) {
  return a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
}

// Draws triangles (xyz: 3 doubles per vertex, tri: 3 ints per face) into the
// rectangle [x0, x0+pw) x [y0, y0+ph); world (cx, cy) in view coordinates maps
// to the rectangle centre, `scale` pixels per metre.
inline void draw_mesh(Image& img, const View& view, const double* xyz, int nv, const int* tri,
                      int nf, int x0, int y0, int pw, int ph, double cx, double cy, double scale,
                      const std::array<double, 3>& color) {
  std::vector<double> sx(nv), sy(nv), sz(nv);
  for (int i = 0; i < nv; ++i) {
    const double* p = xyz + 3 * i;
    sx[i] = x0 + pw * 0.5 + (dot3(view.right, p) - cx) * scale;
    sy[i] = y0 + ph * 0.5 - (dot3(view.up, p) - cy) * scale;
    sz[i] = dot3(view.toward, p) * scale;  // pixels, like x and y
  }
  const double L[3] = {-0.35, 0.55, 0.76};  // light from upper left, toward the viewer
  for (int f = 0; f < nf; ++f) {
    const int a = tri[3 * f], b = tri[3 * f + 1], c = tri[3 * f + 2];
    // Normal in view coordinates (x right, y up, z toward viewer).
    const double ux = sx[b] - sx[a], uy = -(sy[b] - sy[a]), uz = sz[b] - sz[a];
    const double vx = sx[c] - sx[a], vy = -(sy[c] - sy[a]), vz = sz[c] - sz[a];
    double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double nn = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (nn <= 0 || nz <= 0) continue;  // back-facing (outward-oriented mesh)
    nx /= nn;
    ny /= nn;
    nz /= nn;
    const double lam = std::max(0.0, nx * L[0] + ny * L[1] + nz * L[2]);
    const double shade = 0.25 + 0.75 * lam;
    const uint8_t r = static_cast<uint8_t>(std::min(255.0, 255 * color[0] * shade));
    const uint8_t g = static_cast<uint8_t>(std::min(255.0, 255 * color[1] * shade));
    const uint8_t bl = static_cast<uint8_t>(std::min(255.0, 255 * color[2] * shade));
    const int minx = std::max(x0, static_cast<int>(std::floor(std::min({sx[a], sx[b], sx[c]}))));
    const int maxx = std::min(x0 + pw - 1, static_cast<int>(std::ceil(std::max({sx[a], sx[b], sx[c]}))));
    const int miny = std::max(y0, static_cast<int>(std::floor(std::min({sy[a], sy[b], sy[c]}))));
    const int maxy = std::min(y0 + ph - 1, static_cast<int>(std::ceil(std::max({sy[a], sy[b], sy[c]}))));
    const double area = (sx[b] - sx[a]) * (sy[c] - sy[a]) - (sx[c] - sx[a]) * (sy[b] - sy[a]);
    if (std::abs(area) < 1e-12) continue;
    for (int y = miny; y <= maxy; ++y)
      for (int x = minx; x <= maxx; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((sx[b] - px) * (sy[c] - py) - (sx[c] - px) * (sy[b] - py)) / area;
        const double w1 = ((sx[c] - px) * (sy[a] - py) - (sx[a] - px) * (sy[c] - py)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = static_cast<float>(w0 * sz[a] + w1 * sz[b] + w2 * sz[c]);
        float& d = img.depth[static_cast<size_t>(y) * img.w + x];
        if (z <= d) continue;
        d = z;
        img.set(x, y, r, g, bl);
      }
  }
}

// 5x7 glyphs for the labels (rows top to bottom, 5 bits each, MSB left).
inline const uint8_t* glyph(char ch) {
  static const struct { char c; uint8_t rows[7]; } kFont[] = {
      {'0', {14, 17, 19, 21, 25, 17, 14}}, {'1', {4, 12, 4, 4, 4, 4, 14}},
      {'2', {14, 17, 1, 2, 4, 8, 31}},     {'3', {31, 2, 4, 2, 1, 17, 14}},
      {'4', {2, 6, 10, 18, 31, 2, 2}},     {'5', {31, 16, 30, 1, 1, 17, 14}},
      {'6', {6, 8, 16, 30, 17, 17, 14}},   {'7', {31, 1, 2, 4, 8, 8, 8}},
      {'8', {14, 17, 17, 14, 17, 17, 14}}, {'9', {14, 17, 17, 15, 1, 2, 12}},
      {'+', {0, 4, 4, 31, 4, 4, 0}},       {'-', {0, 0, 0, 31, 0, 0, 0}},
      {'=', {0, 0, 31, 0, 31, 0, 0}},      {'.', {0, 0, 0, 0, 0, 12, 12}},
      {',', {0, 0, 0, 0, 12, 4, 8}},       {':', {0, 12, 12, 0, 12, 12, 0}},
      {'(', {2, 4, 8, 8, 8, 4, 2}},        {')', {8, 4, 2, 2, 2, 4, 8}},
      {'/', {0, 1, 2, 4, 8, 16, 0}},       {'%', {24, 25, 2, 4, 8, 19, 3}},
      {'a', {0, 0, 14, 1, 15, 17, 15}},    {'b', {16, 16, 22, 25, 17, 17, 30}},
      {'c', {0, 0, 14, 16, 16, 17, 14}},   {'d', {1, 1, 13, 19, 17, 17, 15}},
      {'e', {0, 0, 14, 17, 31, 16, 14}},   {'f', {6, 9, 8, 28, 8, 8, 8}},
      {'g', {0, 15, 17, 17, 15, 1, 14}},   {'h', {16, 16, 22, 25, 17, 17, 17}},
      {'i', {4, 0, 12, 4, 4, 4, 14}},      {'j', {2, 0, 6, 2, 2, 18, 12}},
      {'k', {16, 16, 18, 20, 24, 20, 18}}, {'l', {12, 4, 4, 4, 4, 4, 14}},
      {'m', {0, 0, 26, 21, 21, 17, 17}},   {'n', {0, 0, 22, 25, 17, 17, 17}},
      {'o', {0, 0, 14, 17, 17, 17, 14}},   {'p', {0, 0, 30, 17, 30, 16, 16}},
      {'q', {0, 0, 13, 19, 15, 1, 1}},     {'r', {0, 0, 22, 25, 16, 16, 16}},
      {'s', {0, 0, 15, 16, 14, 1, 30}},    {'t', {8, 8, 28, 8, 8, 9, 6}},
      {'u', {0, 0, 17, 17, 17, 19, 13}},   {'v', {0, 0, 17, 17, 17, 10, 4}},
      {'w', {0, 0, 17, 17, 21, 21, 10}},   {'x', {0, 0, 17, 10, 4, 10, 17}},
      {'y', {0, 0, 17, 17, 15, 1, 14}},    {'z', {0, 0, 31, 2, 4, 8, 31}},
      {' ', {0, 0, 0, 0, 0, 0, 0}},
  };
  if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');  // lower case only
  for (const auto& g : kFont)
    if (g.c == ch) return g.rows;
  return kFont[sizeof(kFont) / sizeof(kFont[0]) - 1].rows;
}

inline void draw_text(Image& img, int x, int y, const std::string& s, int px = 2) {
  for (char ch : s) {
    const uint8_t* rows = glyph(ch);
    for (int r = 0; r < 7; ++r)
      for (int c = 0; c < 5; ++c)
        if (rows[r] & (16 >> c))
          for (int dy = 0; dy < px; ++dy)
            for (int dx = 0; dx < px; ++dx) img.set(x + c * px + dx, y + r * px + dy, 40, 40, 40);
    x += 6 * px;
  }
}

// Writes an 8-bit RGB PNG; returns false (with a message on stderr) on failure.
inline bool write_png(const Image& img, const char* path) {
  FILE* fp = std::fopen(path, "wb");
  if (!fp) {
    std::perror(path);
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::fprintf(stderr, "%s: libpng error\n", path);
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, img.w, img.h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 9);
  png_write_info(png, info);
  for (int y = 0; y < img.h; ++y)
    png_write_row(png, const_cast<png_bytep>(&img.rgb[static_cast<size_t>(y) * img.w * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(fp) == 0;
}

}  // namespace raster
