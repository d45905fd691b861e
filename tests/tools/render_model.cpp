// render_model: labelled pictures of a body model at given shapes and poses.
//
//   render_model OUT.png [--model FILE.npz] [--scale PX_PER_M] [--cols N] [--big] SPEC...
//
// SPEC is [LABEL:]SHAPE[@POSE]. SHAPE is "0" (the template) or comma-separated
// "bK=V" (beta K, 1-based, set to V sigma), e.g. "b1=2" or "b2=-2,b5=2". POSE is
// one of tests/common/extreme_poses.hpp's poses with '-' for spaces (e.g.
// "@deep-squat") or FILE#N, line N of a text file of 72 pose values per line (a
// fit's output), posed with the library's LBS forward. Each SPEC becomes one
// labelled cell with a front and a side view (--big adds a three-quarter view and
// uses a larger scale); every cell shares one scale and floor line. Without
// --model the embedded default body is drawn. Prints the time the model took to load.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "common/extreme_poses.hpp"
#include "core/model/kinematics.hpp"
#include "io/npz/default_model.hpp"
#include "io/npz/npz.hpp"
#include "tools/raster.hpp"

namespace {

struct Cell {
  std::string label;
  std::vector<double> xyz;
};

bool parse_betas(const std::string& spec, int num_betas, std::vector<double>& beta) {
  beta.assign(num_betas, 0.0);
  if (spec == "0") return true;
  size_t pos = 0;
  while (pos < spec.size()) {
    size_t end = spec.find(',', pos);
    if (end == std::string::npos) end = spec.size();
    int k = 0;
    double v = 0;
    char tail = 0;
    if (std::sscanf(spec.substr(pos, end - pos).c_str(), "b%d=%lf%c", &k, &v, &tail) != 2 ||
        k < 1 || k > num_betas)
      return false;
    beta[k - 1] = v;
    pos = end + 1;
  }
  return true;
}

// A pose by name, or "FILE#N": line N (0-based) of a text file of 72 numbers per line.
bool find_pose(std::string name, std::vector<double>& pose) {
  const size_t hash = name.rfind('#');
  if (hash != std::string::npos) {
    std::FILE* f = std::fopen(name.substr(0, hash).c_str(), "r");
    if (!f) return false;
    const int want = std::atoi(name.c_str() + hash + 1);
    bool ok = false;
    for (int line = 0; line <= want; ++line) {
      int got = 0;
      for (double& x : pose) got += std::fscanf(f, "%lf", &x) == 1;
      ok = got == 72;
      if (!ok) break;
    }
    std::fclose(f);
    return ok;
  }
  for (char& c : name)
    if (c == '-') c = ' ';
  for (const auto& p : mvfit::testing::extreme_poses())
    if (p.name == name) {
      pose = p.pose;
      return true;
    }
  return false;
}

// [LABEL:]SHAPE[@POSE] -> the posed mesh and its label.
bool make_cell(const mvfit::Model& m, const std::string& spec, Cell& cell) {
  std::string s = spec;
  const size_t colon = s.find(':');
  cell.label = colon == std::string::npos ? s : s.substr(0, colon);
  if (colon != std::string::npos) s = s.substr(colon + 1);
  std::vector<double> pose(72, 0.0), beta;
  const size_t at = s.find('@');
  if (at != std::string::npos) {
    if (!find_pose(s.substr(at + 1), pose)) return false;
    s = s.substr(0, at);
  }
  if (!parse_betas(s, m.num_betas(), beta)) return false;
  cell.xyz.resize(3 * m.num_vertices());
  mvfit::forward(m, beta.data(), m.num_betas(), pose.data(), nullptr, cell.xyz.data(), nullptr);
  return true;
}

// Bounds of the cells' projections on a view axis.
void extent(const std::vector<Cell>& cells, const std::array<double, 3>& axis, double& lo,
            double& hi) {
  lo = 1e9;
  hi = -1e9;
  for (const Cell& c : cells)
    for (size_t i = 0; i < c.xyz.size(); i += 3) {
      const double d = raster::dot3(axis, &c.xyz[i]);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: %s OUT.png [--model FILE] [--scale PX] [--cols N] [--big] SPEC...\n",
                 argv[0]);
    return 2;
  }
  const char* out = argv[1];
  const char* model_path = nullptr;
  double scale = 120;
  int cols = 4;
  bool big = false;
  std::vector<std::string> specs;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--model") && i + 1 < argc) {
      model_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--scale") && i + 1 < argc) {
      scale = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--cols") && i + 1 < argc) {
      cols = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--big")) {
      big = true;
      scale = 260;
    } else {
      specs.push_back(argv[i]);
    }
  }
  if (specs.empty() || scale <= 0 || cols <= 0) {
    std::fprintf(stderr, "%s: nothing to render\n", argv[0]);
    return 2;
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<mvfit::Model> loaded;
  try {
    if (model_path) loaded = std::make_unique<mvfit::Model>(mvfit::io::load_model_npz(model_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  const mvfit::Model& model = loaded ? *loaded : mvfit::io::default_model();
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("model '%s' loaded in %.1f ms: %d vertices, %d faces\n", model.name.c_str(),
              std::chrono::duration<double, std::milli>(t1 - t0).count(), model.num_vertices(),
              model.num_faces());

  std::vector<Cell> cells(specs.size());
  for (size_t c = 0; c < specs.size(); ++c)
    if (!make_cell(model, specs[c], cells[c])) {
      std::fprintf(stderr, "%s: bad spec '%s' (want [LABEL:]0|bK=V,...[@POSE])\n", argv[0],
                   specs[c].c_str());
      return 2;
    }

  const double a = 35.0 * M_PI / 180.0;
  const raster::View front = raster::front_view(), side = raster::side_view();
  const raster::View three_quarter{{std::cos(a), 0, -std::sin(a)}, {0, 1, 0}, {std::sin(a), 0, std::cos(a)}};
  std::vector<raster::View> views{front, side};
  if (big) views.push_back(three_quarter);
  // Every view of every cell shares the scale and the vertical placement.
  double ylo, yhi;
  extent(cells, front.up, ylo, yhi);
  const int label_h = big ? 24 : 20, margin = 6;
  const int ch = static_cast<int>((yhi - ylo) * scale) + label_h + 2 * margin;
  std::vector<int> vw;
  std::vector<double> vc;
  int cw = 0;
  for (const raster::View& v : views) {
    double lo, hi;
    extent(cells, v.right, lo, hi);
    vw.push_back(static_cast<int>((hi - lo) * scale) + 2 * margin);
    vc.push_back(0.5 * (lo + hi));
    cw += vw.back();
  }
  const int n = static_cast<int>(cells.size());
  const int ncols = std::min(cols, n), nrows = (n + ncols - 1) / ncols;
  raster::Image img(ncols * cw, nrows * ch);

  const std::array<double, 3> skin{0.86, 0.72, 0.62};
  std::vector<int> tri(model.faces.data(), model.faces.data() + model.faces.size());
  const double cy = 0.5 * (ylo + yhi);
  for (int c = 0; c < n; ++c) {
    const int x0 = (c % ncols) * cw, y0 = (c / ncols) * ch;
    int x = x0;
    for (size_t k = 0; k < views.size(); ++k) {
      raster::draw_mesh(img, views[k], cells[c].xyz.data(), model.num_vertices(), tri.data(),
                        model.num_faces(), x, y0 + label_h, vw[k], ch - label_h, vc[k], cy, scale,
                        skin);
      x += vw[k];
    }
    raster::draw_text(img, x0 + 8, y0 + 4, cells[c].label, big ? 3 : 2);
  }
  if (!raster::write_png(img, out)) return 1;
  std::printf("wrote %s (%d x %d)\n", out, img.w, img.h);
  return 0;
}
