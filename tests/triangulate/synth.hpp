// Synthetic rigs for the triangulation tests: V cameras on a ring of radius
// 4 m, 1.5 m high, all looking at the origin, each with its own distortion.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <string>

#include "core/camera/rig.hpp"
#include "core/camera/rotation.hpp"

namespace synth {

inline mvfit::Camera look_at(const Eigen::Vector3d& centre, const Eigen::Vector3d& target, const std::string& name,
                             int variant) {
  mvfit::Camera c;
  c.name = name;
  c.width = 1920;
  c.height = 1080;
  c.fx = 1200;
  c.fy = 1201;
  c.cx = 955;
  c.cy = 545;
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d(0, 0, 1)).normalized();  // world z is up
  const Eigen::Vector3d y = z.cross(x);                                       // image y points down
  c.R.row(0) = x;
  c.R.row(1) = y;
  c.R.row(2) = z;
  c.t = -c.R * centre;
  switch (variant % 3) {
    case 0: c.model = mvfit::Distortion::opencv; c.dist = {-0.21, 0.05, 0.0007, -0.0004, 0.01, 0, 0, 0}; break;
    case 1: c.model = mvfit::Distortion::fisheye; c.dist = {0.03, -0.01, 0.002, -0.0003, 0, 0, 0, 0}; break;
    default: c.model = mvfit::Distortion::opencv; c.dist = {0.05, -0.02, 0, 0, 0, 0.01, 0.001, 0}; break;
  }
  return c;
}

inline mvfit::Rig ring(int views, double radius = 4.0) {
  mvfit::Rig rig;
  for (int v = 0; v < views; ++v) {
    const double a = 2 * M_PI * v / views + 0.3;
    rig.add(look_at(Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 1.5), Eigen::Vector3d(0, 0, 1.0),
                    "cam" + std::to_string(v), v));
  }
  return rig;
}

}  // namespace synth
