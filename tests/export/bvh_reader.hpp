// An independent BVH reader for the tests: it parses the hierarchy and the
// motion as the Biovision format defines them and poses the skeleton itself
// (forward kinematics from OFFSETs and channels in their listed order), sharing
// no code with mvfit's writer.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace bvhtest {

struct Joint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;
  bool end_site = false;  // an End Site (no channels)
};

struct Bvh {
  std::vector<Joint> joints;  // in file order, End Sites included
  int frames = 0;
  double frame_time = 0;
  std::vector<std::vector<double>> motion;  // per frame, every channel in file order

  int find(const std::string& n) const {
    for (size_t i = 0; i < joints.size(); ++i)
      if (!joints[i].end_site && joints[i].name == n) return static_cast<int>(i);
    return -1;
  }

  // World positions of every joint (End Sites included) in frame f, BVH units.
  std::vector<Eigen::Vector3d> pose(int f) const {
    std::vector<Eigen::Isometry3d> world(joints.size());
    std::vector<Eigen::Vector3d> out(joints.size());
    size_t c = 0;
    for (size_t i = 0; i < joints.size(); ++i) {
      const Joint& j = joints[i];
      Eigen::Vector3d t = j.offset;
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      for (const auto& ch : j.channels) {
        const double v = motion[static_cast<size_t>(f)][c++];
        const double a = v * M_PI / 180.0;
        if (ch == "Xposition") t.x() += v;
        else if (ch == "Yposition") t.y() += v;
        else if (ch == "Zposition") t.z() += v;
        else if (ch == "Xrotation") R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
        else if (ch == "Yrotation") R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
        else if (ch == "Zrotation") R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        else throw std::runtime_error("unknown channel " + ch);
      }
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.linear() = R;
      local.translation() = t;
      world[i] = j.parent < 0 ? local : world[static_cast<size_t>(j.parent)] * local;
      out[i] = world[i].translation();
    }
    return out;
  }
};

inline Bvh read_bvh(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  std::istringstream tok(ss.str());
  auto next = [&]() {
    std::string s;
    if (!(tok >> s)) throw std::runtime_error("unexpected end of file");
    return s;
  };
  auto expect = [&](const std::string& w) {
    const std::string s = next();
    if (s != w) throw std::runtime_error("expected '" + w + "', got '" + s + "'");
  };
  Bvh b;
  expect("HIERARCHY");
  std::vector<int> stack;
  std::string w = next();
  if (w != "ROOT") throw std::runtime_error("expected ROOT");
  for (;;) {
    Joint j;
    if (w == "End") {
      expect("Site");
      j.end_site = true;
      j.name = "End Site";
    } else {
      j.name = next();
    }
    j.parent = stack.empty() ? -1 : stack.back();
    expect("{");
    expect("OFFSET");
    for (int c = 0; c < 3; ++c) j.offset[c] = std::stod(next());
    b.joints.push_back(j);
    stack.push_back(static_cast<int>(b.joints.size()) - 1);
    w = next();
    if (w == "CHANNELS") {
      const int n = std::stoi(next());
      for (int c = 0; c < n; ++c) b.joints.back().channels.push_back(next());
      w = next();
    }
    while (w == "}") {
      stack.pop_back();
      w = next();
      if (stack.empty()) break;
    }
    if (stack.empty()) break;
    if (w != "JOINT" && w != "End") throw std::runtime_error("unexpected '" + w + "' in the hierarchy");
  }
  if (w != "MOTION") throw std::runtime_error("expected MOTION, got " + w);
  expect("Frames:");
  b.frames = std::stoi(next());
  expect("Frame");
  expect("Time:");
  b.frame_time = std::stod(next());
  size_t nch = 0;
  for (const auto& j : b.joints) nch += j.channels.size();
  for (int f = 0; f < b.frames; ++f) {
    std::vector<double> row(nch);
    for (auto& v : row) v = std::stod(next());
    b.motion.push_back(row);
  }
  std::string extra;
  if (tok >> extra) throw std::runtime_error("data after the last frame: " + extra);
  return b;
}

}  // namespace bvhtest
