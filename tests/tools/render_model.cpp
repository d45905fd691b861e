// render_model: pictures of the mannequin at given shapes, in the rest T-pose.
//
//   render_model OUT.png [--scale PX_PER_M] [--cols N] [--big] SPEC...
//
// SPEC is "0" (the template) or comma-separated "bK=V" (beta K, 1-based, set to
// V sigma), e.g. "b1=2" or "b2=-2,b9=2"; a suffix "@pose" poses the body
// (arms lowered, elbow and knee bent, head turned) with the library's LBS
// forward, which shows the skinning weights at work. Each SPEC becomes one labelled cell
// with a front and a side view (--big adds a three-quarter view and uses a
// larger scale). Prints the time make_mannequin() took.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/model/kinematics.hpp"
#include "core/model/mannequin.hpp"
#include "tools/raster.hpp"

namespace {

// A demo pose (SMPL axis-angle, radians): arms lowered, left elbow bent
// forward, right hip and knee flexed, head turned to its left.
std::vector<double> demo_pose() {
  std::vector<double> p(72, 0.0);
  auto set = [&](int j, double x, double y, double z) {
    p[3 * j] = x;
    p[3 * j + 1] = y;
    p[3 * j + 2] = z;
  };
  set(16, 0.0, 0.0, -1.05);  // left shoulder: arm down 60 degrees
  set(17, 0.0, 0.0, 1.15);   // right shoulder
  set(18, 0.0, -1.3, 0.0);   // left elbow: forearm forward
  set(19, 0.0, 0.5, 0.0);
  set(2, -0.7, 0.0, 0.0);    // right hip flexed
  set(5, 1.1, 0.0, 0.0);     // right knee bent
  set(1, 0.2, 0.0, 0.0);
  set(15, 0.0, 0.5, 0.0);    // head turned
  set(3, 0.1, 0.0, 0.0);
  return p;
}

bool parse_spec(std::string spec, int num_betas, std::vector<double>& beta, bool& posed) {
  beta.assign(num_betas, 0.0);
  posed = false;
  const size_t at = spec.find("@pose");
  if (at != std::string::npos && at + 5 == spec.size()) {
    posed = true;
    spec = spec.substr(0, at);
  }
  if (spec == "0") return true;
  size_t pos = 0;
  while (pos < spec.size()) {
    size_t end = spec.find(',', pos);
    if (end == std::string::npos) end = spec.size();
    const std::string item = spec.substr(pos, end - pos);
    int k = 0;
    double v = 0;
    char tail = 0;
    if (std::sscanf(item.c_str(), "b%d=%lf%c", &k, &v, &tail) != 2 || k < 1 || k > num_betas)
      return false;
    beta[k - 1] = v;
    pos = end + 1;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT.png [--scale PX] [--cols N] [--big] SPEC...\n", argv[0]);
    return 2;
  }
  const char* out = argv[1];
  double scale = 120;
  int cols = 4;
  bool big = false;
  std::vector<std::string> specs;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scale") && i + 1 < argc) {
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
  const mvfit::Model model = mvfit::make_mannequin();
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("make_mannequin: %.1f ms, %d vertices, %d faces\n",
              std::chrono::duration<double, std::milli>(t1 - t0).count(), model.num_vertices(),
              model.num_faces());

  // Cell layout in metres: front view 1.9 m wide, side view 0.7 m (1 m posed), 2.05 m tall
  // (enough for +3 sigma), plus a three-quarter view in --big mode.
  const double a = 35.0 * M_PI / 180.0;
  const raster::View three_quarter{{std::cos(a), 0, -std::sin(a)}, {0, 1, 0}, {std::sin(a), 0, std::cos(a)}};
  bool any_posed = false;
  for (const std::string& sp : specs) any_posed = any_posed || sp.find("@pose") != std::string::npos;
  const int fw = static_cast<int>(1.9 * scale);
  const int sw = static_cast<int>((any_posed ? 1.0 : 0.7) * scale);  // room for a forward arm
  const int qw = big ? static_cast<int>(1.6 * scale) : 0;
  const int ch = static_cast<int>(2.05 * scale) + 20;
  const int cw = fw + sw + qw;
  const int n = static_cast<int>(specs.size());
  const int ncols = std::min(cols, n), nrows = (n + ncols - 1) / ncols;
  raster::Image img(ncols * cw, nrows * ch);

  const std::array<double, 3> skin{0.86, 0.74, 0.64};
  std::vector<int> tri(model.faces.data(), model.faces.data() + model.faces.size());
  const double mid_y = model.v_template.col(1).minCoeff() + 1.0;  // feet near the bottom
  for (int c = 0; c < n; ++c) {
    std::vector<double> beta;
    bool posed = false;
    if (!parse_spec(specs[c], model.num_betas(), beta, posed)) {
      std::fprintf(stderr, "%s: bad shape spec '%s' (want 0 or bK=V,... [@pose])\n", argv[0],
                   specs[c].c_str());
      return 2;
    }
    std::vector<double> xyz(model.v_template.data(), model.v_template.data() + model.v_template.size());
    if (posed) {
      const std::vector<double> pose = demo_pose();
      mvfit::forward(model, beta.data(), model.num_betas(), pose.data(), nullptr, xyz.data(), nullptr);
    } else {
      for (int i = 0; i < 3 * model.num_vertices(); ++i)
        for (int k = 0; k < model.num_betas(); ++k) xyz[i] += model.shapedirs(i, k) * beta[k];
    }
    const int x0 = (c % ncols) * cw, y0 = (c / ncols) * ch;
    const int nv = model.num_vertices(), nf = model.num_faces();
    const double cy = mid_y + 0.025 - 10.0 / scale;
    raster::draw_mesh(img, raster::front_view(), xyz.data(), nv, tri.data(), nf, x0, y0 + 20, fw,
                      ch - 20, 0.0, cy, scale, skin);
    raster::draw_mesh(img, raster::side_view(), xyz.data(), nv, tri.data(), nf, x0 + fw, y0 + 20,
                      sw, ch - 20, 0.0, cy, scale, skin);
    if (big)
      raster::draw_mesh(img, three_quarter, xyz.data(), nv, tri.data(), nf, x0 + fw + sw, y0 + 20,
                        qw, ch - 20, 0.0, cy, scale, skin);
    raster::draw_text(img, x0 + 8, y0 + 4, specs[c]);
  }
  if (!raster::write_png(img, out)) return 1;
  std::printf("wrote %s (%d x %d)\n", out, img.w, img.h);
  return 0;
}
