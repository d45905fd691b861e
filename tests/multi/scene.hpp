// Synthetic multi-person scenes for the association and tracking tests: stick
// figures with BODY_25's 25 keypoints (about 1.7 m tall, arms and legs swinging
// as they walk) moving on given paths inside a ring of cameras (world z up),
// projected with noise, missed and wrong keypoints, and on request the
// detector's troubles: fragments (a person split into an upper and a lower
// detection), duplicates, false detections (person-like shapes anywhere in the
// image), people hidden from some views. Every detection carries its truth:
// the actor it shows, or -1.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "core/camera/rig.hpp"

namespace scene {

constexpr int kK = 25;

// BODY_25 in a body frame (x = left, y = up, z = forward), metres, standing.
inline const double (&rest())[kK][3] {
  static const double r[kK][3] = {
      {0, 1.62, 0.08},     {0, 1.45, 0},         {-0.18, 1.42, 0},     {-0.22, 1.15, 0},    {-0.24, 0.90, 0.05},
      {0.18, 1.42, 0},     {0.22, 1.15, 0},      {0.24, 0.90, 0.05},   {0, 0.95, 0},        {-0.10, 0.93, 0},
      {-0.11, 0.50, 0.02}, {-0.11, 0.08, -0.02}, {0.10, 0.93, 0},      {0.11, 0.50, 0.02},  {0.11, 0.08, -0.02},
      {-0.03, 1.66, 0.07}, {0.03, 1.66, 0.07},   {-0.07, 1.63, -0.01}, {0.07, 1.63, -0.01}, {0.12, 0.02, 0.15},
      {0.15, 0.02, 0.13},  {0.11, 0.03, -0.06},  {-0.12, 0.02, 0.15},  {-0.15, 0.02, 0.13}, {-0.11, 0.03, -0.06}};
  return r;
}

// An actor: where it stands and which way it faces in a frame (false: absent).
struct Actor {
  std::function<bool(int frame, Eigen::Vector2d* pos, double* heading)> path;
  double scale = 1.0;
};

// Keypoints in the world: the rest figure scaled, limbs swung by the walking
// phase, turned to `heading` (about world z) and put at pos (on the floor).
inline std::vector<Eigen::Vector3d> figure(const Eigen::Vector2d& pos, double heading, double scale, double phase) {
  std::vector<Eigen::Vector3d> out;
  const double s = std::sin(phase), c = std::cos(heading), sh = std::sin(heading);
  for (int k = 0; k < kK; ++k) {
    double x = rest()[k][0], y = rest()[k][1], z = rest()[k][2];
    const bool right = x < 0;
    const double sw = right ? s : -s;
    if (k == 3 || k == 6) z += 0.10 * sw;           // elbows
    if (k == 4 || k == 7) z += 0.22 * sw, y += 0.03 * std::abs(sw);  // wrists
    if (k == 10 || k == 13) z -= 0.12 * sw;         // knees
    if (k == 11 || k == 14 || k >= 19) z -= 0.25 * sw, y += (k >= 19 ? 0.0 : 0.02 * std::abs(sw));  // feet
    x *= scale, y *= scale, z *= scale;
    // body (x left, y up, z forward) -> world (x, y, z up), facing +y at heading 0
    const double wx = -x, wy = z;
    out.emplace_back(pos.x() + c * wx - sh * wy, pos.y() + sh * wx + c * wy, y);
  }
  return out;
}

struct Options {
  double noise_px = 2.0;
  double miss = 0.05;           // a keypoint not detected
  double outlier = 0.01;        // a keypoint detected 40-120 px away
  double fragment = 0.0;        // a detection split in two (upper, lower body)
  double duplicate = 0.0;       // a detection reported twice
  double hide = 0.0;            // an actor not detected in a view
  int false_per_view = 0;       // person-like false detections per view
  double false_conf = 0.6;      // their confidence
};

struct Frame {
  std::vector<double> keypoints;             // [view][person][K][3]
  std::vector<size_t> counts;                // per view
  std::vector<int> truth;                    // per detection: actor or -1
  std::vector<int> part;                     // per detection: 0 whole, 1 upper fragment, 2 lower fragment, 3 duplicate
  std::vector<std::vector<Eigen::Vector3d>> actors;  // per actor: K points, empty if absent
};

class Generator {
 public:
  Generator(const mvfit::Rig& rig, std::vector<Actor> actors, Options o, unsigned seed)
      : rig_(rig), actors_(std::move(actors)), o_(o), rng_(seed) {}

  Frame make(int f) {
    Frame out;
    for (const Actor& a : actors_) {
      Eigen::Vector2d p;
      double h = 0;
      if (a.path(f, &p, &h)) out.actors.push_back(figure(p, h, a.scale, 0.35 * f));
      else out.actors.emplace_back();
    }
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> n(0, 1);
    for (int v = 0; v < rig_.size(); ++v) {
      const mvfit::Camera& cam = rig_[v];
      struct Det { std::vector<double> kp; int truth, part; };
      std::vector<Det> dets;
      std::vector<std::vector<double>> shapes;  // projected actors, for false detections
      for (size_t a = 0; a < out.actors.size(); ++a) {
        if (out.actors[a].empty()) continue;
        std::vector<double> kp(3 * kK, 0.0);
        int seen = 0;
        for (int k = 0; k < kK; ++k) {
          Eigen::Vector2d px;
          if (!cam.project(out.actors[a][static_cast<size_t>(k)], &px)) continue;
          if (px.x() < 0 || px.y() < 0 || px.x() >= cam.width || px.y() >= cam.height) continue;
          kp[3 * k] = px.x() + o_.noise_px * n(rng_);
          kp[3 * k + 1] = px.y() + o_.noise_px * n(rng_);
          kp[3 * k + 2] = 0.5 + 0.45 * u(rng_);
          ++seen;
        }
        shapes.push_back(kp);
        if (seen < 4 || u(rng_) < o_.hide) continue;
        for (int k = 0; k < kK; ++k) {
          if (u(rng_) < o_.miss) kp[3 * k] = kp[3 * k + 1] = kp[3 * k + 2] = 0;
          else if (kp[3 * k + 2] > 0 && u(rng_) < o_.outlier) {
            const double r = 40 + 80 * u(rng_), t = 2 * M_PI * u(rng_);
            kp[3 * k] += r * std::cos(t), kp[3 * k + 1] += r * std::sin(t);
          }
        }
        if (u(rng_) < o_.fragment) {  // upper body (head, arms) and the rest
          std::vector<double> up(3 * kK, 0.0), low(3 * kK, 0.0);
          for (int k = 0; k < kK; ++k) {
            const bool upper = k <= 7 || (k >= 15 && k <= 18);
            std::copy_n(&kp[3 * k], 3, upper ? &up[3 * k] : &low[3 * k]);
          }
          dets.push_back({up, static_cast<int>(a), 1});
          dets.push_back({low, static_cast<int>(a), 2});
          continue;
        }
        dets.push_back({kp, static_cast<int>(a), 0});
        if (u(rng_) < o_.duplicate) {
          std::vector<double> d = kp;
          for (int k = 0; k < kK; ++k) {
            if (u(rng_) < 0.3) d[3 * k] = d[3 * k + 1] = d[3 * k + 2] = 0;
            else if (d[3 * k + 2] > 0) d[3 * k] += 3 * n(rng_), d[3 * k + 1] += 3 * n(rng_), d[3 * k + 2] *= 0.8;
          }
          dets.push_back({d, static_cast<int>(a), 3});
        }
      }
      for (int i = 0; i < o_.false_per_view; ++i) {  // a person-like shape anywhere, any size
        std::vector<double> kp(3 * kK, 0.0);
        if (shapes.empty()) {
          for (int k = 0; k < kK; ++k)
            kp[3 * k] = cam.width * u(rng_), kp[3 * k + 1] = cam.height * u(rng_), kp[3 * k + 2] = o_.false_conf;
        } else {
          const std::vector<double>& s = shapes[static_cast<size_t>(u(rng_) * shapes.size()) % shapes.size()];
          const double sc = 0.5 + u(rng_), dx = cam.width * u(rng_), dy = cam.height * u(rng_);
          double mx = 0, my = 0;
          int m = 0;
          for (int k = 0; k < kK; ++k)
            if (s[3 * k + 2] > 0) mx += s[3 * k], my += s[3 * k + 1], ++m;
          if (m) mx /= m, my /= m;
          for (int k = 0; k < kK; ++k)
            if (s[3 * k + 2] > 0 && u(rng_) > 0.2)
              kp[3 * k] = dx + sc * (s[3 * k] - mx), kp[3 * k + 1] = dy + sc * (s[3 * k + 1] - my),
              kp[3 * k + 2] = o_.false_conf;
        }
        dets.push_back({kp, -1, 0});
      }
      std::shuffle(dets.begin(), dets.end(), rng_);
      out.counts.push_back(dets.size());
      for (const Det& d : dets) {
        out.keypoints.insert(out.keypoints.end(), d.kp.begin(), d.kp.end());
        out.truth.push_back(d.truth);
        out.part.push_back(d.part);
      }
    }
    return out;
  }

 private:
  const mvfit::Rig& rig_;
  std::vector<Actor> actors_;
  Options o_;
  std::mt19937 rng_;
};

// A walker on a circle of radius r about c (counter-clockwise), facing along it.
inline Actor circle(Eigen::Vector2d c, double r, double phase, double speed_rad, int from = 0, int to = 1 << 30) {
  Actor a;
  a.path = [=](int f, Eigen::Vector2d* p, double* h) {
    if (f < from || f >= to) return false;
    const double t = phase + speed_rad * f;
    *p = c + r * Eigen::Vector2d(std::cos(t), std::sin(t));
    *h = t;  // facing (-sin h, cos h): the tangent of a counter-clockwise circle
    return true;
  };
  return a;
}

// A walker on a line from a to b over frames [from, to).
inline Actor line(Eigen::Vector2d a, Eigen::Vector2d b, int from, int to) {
  Actor x;
  x.path = [=](int f, Eigen::Vector2d* p, double* h) {
    if (f < from || f >= to) return false;
    const double t = static_cast<double>(f - from) / std::max(1, to - from - 1);
    *p = a + t * (b - a);
    const Eigen::Vector2d d = b - a;
    *h = std::atan2(-d.x(), d.y());
    return true;
  };
  return x;
}

}  // namespace scene
