#include "capture.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace bench {
namespace {

using Eigen::Vector3d;

// A camera at centre c looking at target (world y up; camera x right, y down).
mvfit::Camera look_at(const std::string& name, int w, int h, double f, const Vector3d& c,
                      const Vector3d& target, double k1, double k2, double p1, double p2) {
  mvfit::Camera cam;
  cam.name = name;
  cam.width = w;
  cam.height = h;
  cam.fx = f;
  cam.fy = f * 1.002;  // slightly non-square pixels, as calibrations report
  cam.cx = 0.5 * w + 3.5;
  cam.cy = 0.5 * h - 2.0;
  cam.model = mvfit::Distortion::opencv;
  cam.dist = {k1, k2, p1, p2, 0, 0, 0, 0};
  const Vector3d z = (target - c).normalized();
  const Vector3d x = Vector3d(0, -1, 0).cross(z).normalized();
  const Vector3d y = z.cross(x);
  cam.R.row(0) = x.transpose();
  cam.R.row(1) = y.transpose();
  cam.R.row(2) = z.transpose();
  cam.t = -cam.R * c;
  return cam;
}

Vector3d on_circle(double azimuth_deg, double dist, double height) {
  const double a = azimuth_deg * M_PI / 180.0;
  return {dist * std::sin(a), height, dist * std::cos(a)};
}

}  // namespace

RigSpec humaneva_like_rig() {
  // HumanEva-I's colour cameras stand at roughly 90-degree steps around a
  // 3 x 4 m capture area, about 3-4 m from its centre, at head height or above.
  std::vector<mvfit::Camera> cams = {
      look_at("C1", 1000, 1000, 1100, on_circle(15, 3.3, 1.6), {0, 0.95, 0}, -0.18, 0.05, 0.0008, -0.0005),
      look_at("C2", 1000, 1000, 1120, on_circle(110, 3.8, 1.9), {0, 0.9, 0}, -0.15, 0.03, -0.0004, 0.0006),
      look_at("C3", 1000, 1000, 1090, on_circle(230, 3.5, 1.7), {0, 0.9, 0}, -0.20, 0.07, 0.0005, 0.0003)};
  return {"HumanEva-like: 3 cameras, 1000x1000 px, f ~ 1100 px, 3.3-3.8 m", "he3", mvfit::Rig(cams)};
}

RigSpec h36m_like_rig() {
  // Human3.6M: four cameras in the corners of the room, ~4.5-5 m from the
  // subject, 1.5-1.9 m high.
  std::vector<mvfit::Camera> cams = {
      look_at("54138969", 1920, 1080, 1480, on_circle(45, 4.7, 1.55), {0, 0.9, 0}, -0.21, 0.12, -0.0009, -0.0007),
      look_at("55011271", 1920, 1080, 1500, on_circle(135, 4.5, 1.85), {0, 0.9, 0}, -0.19, 0.09, 0.0006, 0.0004),
      look_at("58860488", 1920, 1080, 1510, on_circle(225, 5.0, 1.6), {0, 0.9, 0}, -0.20, 0.10, 0.0001, -0.0008),
      look_at("60457274", 1920, 1080, 1490, on_circle(315, 4.8, 1.75), {0, 0.9, 0}, -0.19, 0.11, -0.0005, 0.0002)};
  return {"Human3.6M-like: 4 cameras, 1920x1080 px, f ~ 1500 px, 4.5-5 m", "h36m4", mvfit::Rig(cams)};
}

// Left/right keypoint pairs of a layout by name ("LKnee" <-> "RKnee").
std::vector<std::pair<int, int>> lr_pairs(const mvfit::Layout& l) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < l.size(); ++i) {
    const std::string& n = l.keypoints[i];
    if (n.size() < 2 || n[0] != 'L') continue;
    const int j = l.find("R" + n.substr(1));
    if (j >= 0) out.push_back({i, j});
  }
  return out;
}

std::string DetectorSpec::label() const {
  char b[160];
  std::snprintf(b, sizeof b, "σ = %g px, %g %% outliers, %g %% swapped frames", noise_px,
                100 * outlier_rate, 100 * swap_rate);
  return b;
}

double Rng::uniform(double lo, double hi) {
  uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
}

double Rng::gauss() {
  const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Detector::Detector(const mvfit::Rig& rig, const mvfit::Model& model, std::vector<std::pair<int, int>> lr)
    : rig_(rig), model_(model), lr_(std::move(lr)) {
  for (int v = 0; v < rig.size(); ++v) {
    zw_.push_back((rig[v].width + 1) / 2);
    zh_.push_back((rig[v].height + 1) / 2);
    zbuf_.emplace_back(static_cast<size_t>(zw_.back()) * zh_.back());
  }
}

void Detector::rasterize(int view, const mvfit::MatX3& verts) {
  const mvfit::Camera& cam = rig_[view];
  const int w = zw_[view], h = zh_[view];
  std::vector<float>& zb = zbuf_[view];
  std::fill(zb.begin(), zb.end(), std::numeric_limits<float>::infinity());
  const int n = static_cast<int>(verts.rows());
  px_.resize(2 * n);
  pz_.resize(n);
  pok_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Vector3d X = verts.row(i).transpose();
    Eigen::Vector2d p;
    pz_[i] = cam.to_camera(X).z();
    pok_[i] = cam.project(X, &p);
    px_[2 * i] = 0.5 * p.x() - 0.5;  // half-resolution pixel centres
    px_[2 * i + 1] = 0.5 * p.y() - 0.5;
  }
  const auto& F = model_.faces;
  for (int f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (!pok_[a] || !pok_[b] || !pok_[c]) continue;
    const double ax = px_[2 * a], ay = px_[2 * a + 1], bx = px_[2 * b], by = px_[2 * b + 1];
    const double cx = px_[2 * c], cy = px_[2 * c + 1];
    const double area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({ax, bx, cx}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({ax, bx, cx}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({ay, by, cy}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({ay, by, cy}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        // Barycentric coordinates; both windings count (no back-face culling).
        const double l0 = ((bx - x) * (cy - y) - (by - y) * (cx - x)) / area;
        const double l1 = ((cx - x) * (ay - y) - (cy - y) * (ax - x)) / area;
        const double l2 = 1.0 - l0 - l1;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        const float z = static_cast<float>(l0 * pz_[a] + l1 * pz_[b] + l2 * pz_[c]);
        float& d = zb[static_cast<size_t>(y) * w + x];
        if (z < d) d = z;
      }
  }
}

double Detector::depth_at(int view, double u, double v) const {
  const int x = static_cast<int>(std::lround(0.5 * u - 0.5)), y = static_cast<int>(std::lround(0.5 * v - 0.5));
  if (x < 0 || y < 0 || x >= zw_[view] || y >= zh_[view]) return std::numeric_limits<double>::infinity();
  return zbuf_[view][static_cast<size_t>(y) * zw_[view] + x];
}

std::vector<double> Detector::detect(const mvfit::MatX3& verts, const mvfit::MatX3& kp,
                                     const DetectorSpec& spec, Rng& rng, Stats* st) {
  const int K = static_cast<int>(kp.rows()), V = rig_.size();
  std::vector<double> obs(static_cast<size_t>(V) * K * 3, 0.0);
  // How deep each keypoint sits under the skin: the distance to the nearest
  // vertex. A keypoint is occluded when the first surface along its ray is
  // clearly in front of its own skin.
  std::vector<double> skin(K);
  for (int k = 0; k < K; ++k) skin[k] = std::sqrt((verts.rowwise() - kp.row(k)).rowwise().squaredNorm().minCoeff());
  Stats s;
  for (int v = 0; v < V; ++v) {
    const mvfit::Camera& cam = rig_[v];
    rasterize(v, verts);
    for (int k = 0; k < K; ++k) {
      double* o = &obs[(static_cast<size_t>(v) * K + k) * 3];
      const Vector3d X = kp.row(k).transpose();
      Eigen::Vector2d p;
      if (!cam.project(X, &p)) continue;
      if (p.x() < 0 || p.y() < 0 || p.x() >= cam.width || p.y() >= cam.height) {
        ++s.outside;
        continue;
      }
      ++s.observed;
      // Near the border the detector is less sure (part of the limb is cut off).
      const double edge = std::min({p.x(), p.y(), cam.width - p.x(), cam.height - p.y()});
      const double edge_factor = std::min(1.0, 0.3 + edge / 40.0);
      const double occ = cam.to_camera(X).z() - depth_at(v, p.x(), p.y()) - 1.5 * skin[k] - 0.03;
      double conf = rng.uniform(0.75, 0.95) * edge_factor, sigma = spec.noise_px;
      if (occ > 0) {  // hidden behind another body part: low confidence, worse guess
        ++s.occluded;
        const double f = std::exp(-occ / 0.1);
        conf *= std::max(0.08, f);
        sigma *= 1.0 + 2.0 * (1.0 - f);
      }
      o[0] = p.x() + sigma * rng.gauss();
      o[1] = p.y() + sigma * rng.gauss();
      o[2] = conf;
      if (spec.outlier_rate > 0 && rng.uniform() < spec.outlier_rate) {
        ++s.outliers;  // a confident, wrong detection (another limb, the background)
        const double r = rng.uniform(30, 150), a = rng.uniform(0, 2 * M_PI);
        o[0] += r * std::cos(a);
        o[1] += r * std::sin(a);
        o[2] = rng.uniform(0.7, 0.95);
      }
    }
  }
  if (spec.swap_rate > 0 && rng.uniform() < spec.swap_rate) {
    const int v = std::min(V - 1, static_cast<int>(rng.uniform(0, V)));
    ++s.swapped_views;
    for (const auto& [l, r] : lr_)
      for (int c = 0; c < 3; ++c)
        std::swap(obs[(static_cast<size_t>(v) * K + l) * 3 + c], obs[(static_cast<size_t>(v) * K + r) * 3 + c]);
  }
  if (st) {
    st->observed += s.observed;
    st->occluded += s.occluded;
    st->outside += s.outside;
    st->outliers += s.outliers;
    st->swapped_views += s.swapped_views;
  }
  return obs;
}

}  // namespace bench
