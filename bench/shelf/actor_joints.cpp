#include "actor_joints.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "report.hpp"

namespace shelf {

namespace {

// Shelf's 15 joints minus the bottom and top of the head: the 13 of the mean.
bool in_mean13(int j) { return j != 12 && j != 13; }

// p - g in the annotated person's frame (x = left hip - right hip, y = up the
// trunk to the shoulders' midpoint, z = x cross y: forward), from the truth
// alone, so that two bodies' fits are decomposed alike.
std::array<double, 3> in_truth_frame(const std::vector<double>& gt, const double* p, const double* g) {
  using V = std::array<double, 3>;
  auto at = [&gt](int j) { return V{gt[3 * j], gt[3 * j + 1], gt[3 * j + 2]}; };
  auto dot = [](const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto unit = [&dot](V a) {
    const double n = std::sqrt(dot(a, a));
    for (double& c : a) c /= n;
    return a;
  };
  const V rh = at(2), lh = at(3), rs = at(8), ls = at(9);
  const V x = unit({lh[0] - rh[0], lh[1] - rh[1], lh[2] - rh[2]});
  V y;
  for (int c = 0; c < 3; ++c) y[c] = 0.5 * (rs[c] + ls[c]) - 0.5 * (rh[c] + lh[c]);
  const double yx = dot(y, x);
  for (int c = 0; c < 3; ++c) y[c] -= yx * x[c];
  y = unit(y);
  const V z{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  const V e{p[0] - g[0], p[1] - g[1], p[2] - g[2]};
  return {dot(e, x), dot(e, y), dot(e, z)};
}

}  // namespace

std::string per_actor_joint_tables(const ShelfData& d, const std::vector<ActorRun>& runs, const Predictor& mid,
                                   const FrameFilter& held, const std::string& held_name) {
  const size_t A = runs.size();
  std::vector<std::string> head{"Shelf joint"};
  std::vector<ActorScore> sc(A);
  std::vector<std::vector<Mean3>> off(A, std::vector<Mean3>(15));
  const FrameFilter all = [](size_t) { return true; };
  for (size_t i = 0; i < A; ++i) {
    const FrameFilter& keep = i == 0 ? held : all;
    sc[i] = score(d, i, runs[i], mid, keep);
    head.push_back(i == 0 ? "actor " + d.actors[0] + ", " + held_name : "actor " + d.actors[i]);
    for (size_t f = 0; f < d.frames.size(); ++f) {
      const FrameOut& fo = runs[i].frames[f];
      if (!keep(f) || !runs[i].ran[f] || !fo.fitted) continue;
      bool frame_ok = true;  // the truth frame needs the hips and shoulders
      for (int j : {2, 3, 8, 9}) frame_ok = frame_ok && std::isfinite(d.gt[i][f][3 * j]);
      if (!frame_ok) continue;
      const std::vector<double> p = mid(fo);
      if (p.empty()) continue;
      for (int j = 0; j < 15; ++j)
        if (std::isfinite(d.gt[i][f][3 * j]))
          off[i][j].add(in_truth_frame(d.gt[i][f], &p[3 * j], &d.gt[i][f][3 * j]).data());
    }
  }
  Table err(head), where(head);
  for (int j = 0; j < 15; ++j) {
    if (!in_mean13(j)) continue;
    std::vector<std::string> r{d.truth_joints[j]}, w{d.truth_joints[j]};
    for (size_t i = 0; i < A; ++i) {
      r.push_back(fmt("%.1f", sc[i].joint_mm(j)));
      const Mean3& m = off[i][j];
      w.push_back(fmt("%+.0f", 1000 * m.get(0)) + ", " + fmt("%+.0f", 1000 * m.get(1)) + ", " +
                  fmt("%+.0f", 1000 * m.get(2)));
    }
    err.row(r);
    where.row(w);
  }
  std::vector<std::string> mean{"13-joint mean"};
  for (size_t i = 0; i < A; ++i) mean.push_back(fmt("%.1f", sc[i].mean13_mm()));
  err.row(mean);
  std::ostringstream md;
  md << "\n#### Per joint and actor (mm), fit at the defaults\n\nShelf's pelvis rule (map `shelf`: pelvis = "
        "the midpoint of the fitted hip joints); the 13 joints of the mean.\n\n"
     << err.str()
     << "\nMean fitted − truth per joint and actor (mm), in the annotated person's frame (x = left hip − right "
        "hip, y = up the trunk to the shoulders' midpoint, z = forward), which does not depend on the body "
        "fitted:\n\n"
     << where.str();
  return md.str();
}

}  // namespace shelf
