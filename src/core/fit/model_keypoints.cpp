#include "core/fit/model_keypoints.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "core/common/error.hpp"
#include "core/fit/joint_roles.hpp"

namespace mvfit::fit {
namespace {

// The distinct vertices the layout needs, in first-use order.
std::vector<int> collect_vertices(const Model& model, const FitLayout& layout) {
  std::vector<int> ids;
  for (const FitKeypoint& k : layout.keypoints)
    for (const KeypointSource& s : k.sources) {
      if ((s.joint >= 0) == (s.vertex >= 0))
        fail(Errc::inval, "keypoint '" + k.name + "': a source needs exactly one of joint/vertex");
      if (s.joint >= model.num_joints())
        fail(Errc::inval, "keypoint '" + k.name + "': joint " + std::to_string(s.joint) +
                              " out of range (the model has " + std::to_string(model.num_joints()) +
                              " joints)");
      if (s.vertex >= model.num_vertices())
        fail(Errc::inval, "keypoint '" + k.name + "': vertex " + std::to_string(s.vertex) +
                              " out of range");
      if (s.vertex >= 0 && std::find(ids.begin(), ids.end(), s.vertex) == ids.end())
        ids.push_back(s.vertex);
      const bool offset = s.offset[0] != 0.0 || s.offset[1] != 0.0 || s.offset[2] != 0.0;
      if (s.vertex >= 0 && (offset || s.frame >= 0))
        fail(Errc::inval, "keypoint '" + k.name + "': a vertex source cannot carry an offset");
      if (s.frame < -1 || s.frame >= model.num_joints())
        fail(Errc::inval, "keypoint '" + k.name + "': offset frame " + std::to_string(s.frame) +
                              " out of range");
      for (double o : s.offset)
        if (!std::isfinite(o)) fail(Errc::inval, "keypoint '" + k.name + "': offset is not finite");
    }
  return ids;
}

}  // namespace

FitLayout joints_layout(const Model& model) {
  FitLayout l;
  l.name = "model_joints";
  for (int j = 0; j < model.num_joints(); ++j) {
    FitKeypoint k;
    k.name = model.joint_names[j];
    k.sources.push_back({j, -1, 1.0});
    l.keypoints.push_back(k);
    if (model.parents[j] >= 0) l.edges.push_back({model.parents[j], j});
  }
  return l;
}

ModelKeypoints::ModelKeypoints(const Model& model, const FitLayout& layout, int num_betas, bool free_offsets,
                               int num_expression)
    : layout_(layout), kin_(model, collect_vertices(model, layout), num_betas, num_expression) {
  for (const auto& e : layout_.edges)
    if (e.first < 0 || e.second < 0 || e.first >= layout_.size() || e.second >= layout_.size() ||
        e.first == e.second)
      fail(Errc::inval, "layout edge (" + std::to_string(e.first) + ", " +
                            std::to_string(e.second) + ") out of range");
  const std::vector<int>& ids = kin_.vertex_ids();
  terms_.resize(layout_.keypoints.size());
  for (size_t k = 0; k < layout_.keypoints.size(); ++k)
    for (const KeypointSource& s : layout_.keypoints[k].sources) {
      int row = s.joint;
      if (s.vertex >= 0)
        row = model.num_joints() + static_cast<int>(std::find(ids.begin(), ids.end(), s.vertex) - ids.begin());
      Term t;
      t.row = row;
      t.weight = s.weight;
      if (s.joint >= 0 && (s.offset[0] != 0.0 || s.offset[1] != 0.0 || s.offset[2] != 0.0)) {
        t.has_offset = true;
        t.frame = s.frame >= 0 ? s.frame : s.joint;
        t.offset = Eigen::Vector3d(s.offset[0], s.offset[1], s.offset[2]);
        const std::vector<int>& parents = model.parents;
        for (int a = t.frame; a >= 0; a = parents[static_cast<size_t>(a)]) t.frame_chain.push_back(a);
      }
      terms_[k].push_back(std::move(t));
    }
  for (size_t k = 0; k < layout_.keypoints.size(); ++k) {
    if (terms_[k].empty()) continue;
    double sum = 0.0;
    for (const Term& t : terms_[k]) sum += t.weight;
    // The translation moves every source, so a blend must be affine.
    if (std::abs(sum - 1.0) > 1e-6)
      fail(Errc::inval, "keypoint '" + layout_.keypoints[k].name + "': source weights sum to " +
                            std::to_string(sum) + ", not 1");
  }
  if (free_offsets) make_groups(model);
  eval_ = kin_.make_eval();
}

// Offset terms of one kind share a group: the same frame (a right-side frame
// counts as its left twin) and the same offset once the right side's x is
// mirrored. The side is the source joint's (a right hip riding on the pelvis
// is mirrored; a neck term on spine3 is central and moves only in y and z).
void ModelKeypoints::make_groups(const Model& model) {
  auto side_of = [&](int j) { return joint_role(model.joint_names[static_cast<size_t>(j)]).side; };
  auto left_twin = [&](int j) {
    if (side_of(j) >= 0) return j;
    const std::string n = "left_" + model.joint_names[static_cast<size_t>(j)].substr(6);
    const auto it = std::find(model.joint_names.begin(), model.joint_names.end(), n);
    return it == model.joint_names.end() ? j : static_cast<int>(it - model.joint_names.begin());
  };
  const int nj = model.num_joints();
  for (size_t k = 0; k < terms_.size(); ++k)
    for (Term& t : terms_[k]) {
      if (!t.has_offset || t.row >= nj) continue;
      const int side = side_of(t.row);
      OffsetGroup g;
      g.frame = left_twin(t.frame);
      g.central = side == 0;
      g.offset = {side < 0 ? -t.offset.x() : t.offset.x(), t.offset.y(), t.offset.z()};
      t.mirror = Eigen::Vector3d(side < 0 ? -1.0 : side > 0 ? 1.0 : 0.0, 1.0, 1.0);
      auto same = [&](const OffsetGroup& h) {
        return h.frame == g.frame && h.central == g.central && std::abs(h.offset[0] - g.offset[0]) < 1e-9 &&
               std::abs(h.offset[1] - g.offset[1]) < 1e-9 && std::abs(h.offset[2] - g.offset[2]) < 1e-9;
      };
      const auto it = std::find_if(groups_.begin(), groups_.end(), same);
      t.group = static_cast<int>(it - groups_.begin());
      if (it == groups_.end()) {
        g.weight = t.weight;
        groups_.push_back(g);
      } else {
        it->weight = std::max(it->weight, t.weight);
      }
    }
  for (auto& ts : terms_)
    for (Term& t : ts)
      if (t.group >= 0) t.mirror /= groups_[static_cast<size_t>(t.group)].weight;
}

bool ModelKeypoints::source_offset(int k, const double* betas, double out[3]) const {
  for (const Term& t : terms_[static_cast<size_t>(k)]) {
    if (!t.has_offset) continue;
    Eigen::Vector3d o = t.offset;
    if (t.group >= 0)
      o += t.mirror.cwiseProduct(Eigen::Map<const Eigen::Vector3d>(betas + kin_.num_coefficients() + 3 * t.group));
    for (int c = 0; c < 3; ++c) out[c] = o[c];
    return true;
  }
  return false;
}

KeypointEval ModelKeypoints::make_eval() const {
  KeypointEval e;
  const int k = layout_.size();
  e.points = MatX3::Zero(k, 3);
  e.d_pose = MatX::Zero(3 * k, kin_.model().num_pose_params());
  e.d_betas = MatX::Zero(3 * k, num_betas());
  return e;
}

void ModelKeypoints::evaluate(const double* betas, const double* pose, const double* trans,
                              bool with_jacobians, KeypointEval& out) {
  kin_.evaluate(betas, pose, trans, with_jacobians, eval_);
  if (out.points.rows() != layout_.size() || out.d_pose.cols() != kin_.model().num_pose_params() ||
      out.d_betas.cols() != num_betas())
    out = make_eval();
  if (static_cast<int>(full_cols_.size()) != kin_.model().num_joints()) {
    full_cols_.resize(static_cast<size_t>(kin_.model().num_joints()));
    for (size_t a = 0; a < full_cols_.size(); ++a) full_cols_[a] = 3 * static_cast<int>(a);
  }
  assemble(eval_, betas, with_jacobians, full_cols_, out);
}

void ModelKeypoints::hold(const double* betas, const double* pose, const std::vector<int>& free_joints) {
  kin_.hold(betas, pose, free_joints);
  held_betas_.assign(betas, betas + num_betas());
  held_cols_.assign(static_cast<size_t>(kin_.model().num_joints()), -1);
  for (size_t f = 0; f < free_joints.size(); ++f) held_cols_[free_joints[f]] = 3 * static_cast<int>(f);
  if (held_eval_.d_joints_d_pose.cols() != 3 * static_cast<int>(free_joints.size())) held_eval_ = kin_.make_held_eval();
}

KeypointEval ModelKeypoints::make_held_eval() const {
  KeypointEval e;
  const int k = layout_.size();
  e.points = MatX3::Zero(k, 3);
  e.d_pose = MatX::Zero(3 * k, 3 * static_cast<int>(kin_.held_joints().size()));
  e.d_betas = MatX::Zero(3 * k, 0);
  return e;
}

void ModelKeypoints::evaluate_held(const double* pose, const double* trans, bool with_jacobians, KeypointEval& out) {
  if (held_betas_.size() != static_cast<size_t>(num_betas()))
    fail(Errc::inval, "ModelKeypoints::evaluate_held: no hold() before");
  kin_.evaluate_held(pose, trans, with_jacobians, held_eval_);
  if (out.points.rows() != layout_.size() || out.d_pose.cols() != held_eval_.d_joints_d_pose.cols() ||
      out.d_betas.cols() != 0)
    out = make_held_eval();
  assemble(held_eval_, held_betas_.data(), with_jacobians, held_cols_, out);
}

void ModelKeypoints::assemble(const PoseEval& ev, const double* betas, bool with_jacobians,
                              const std::vector<int>& cols, KeypointEval& out) const {
  const int nk = layout_.size();
  out.points.setZero();
  if (with_jacobians) out.d_betas.setZero();
  const int nj = kin_.model().num_joints(), nb = kin_.num_coefficients();
  const bool with_betas = out.d_betas.cols() > 0;
  for (int k = 0; k < nk; ++k) {
    // The pose Jacobian's rows are assigned by a keypoint's first term (one
    // pass over 3K x 3J instead of a memset and an add: the part stages'
    // keypoints evaluate tens of times per frame).
    if (with_jacobians && terms_[k].empty()) out.d_pose.middleRows(3 * k, 3).setZero();
    bool first = true;
    for (const Term& t : terms_[k]) {
      const bool joint = t.row < nj;
      const int r = joint ? t.row : t.row - nj;
      out.points.row(k) += t.weight * (joint ? ev.joints.row(r) : ev.points.row(r));
      Eigen::Vector3d offset = t.offset;
      if (t.group >= 0)
        offset += t.mirror.cwiseProduct(Eigen::Map<const Eigen::Vector3d>(betas + nb + 3 * t.group));
      const Eigen::Matrix3d& q = ev.rotations[static_cast<size_t>(t.frame >= 0 ? t.frame : 0)];
      if (t.has_offset) out.points.row(k) += t.weight * (q * offset).transpose();
      if (!with_jacobians) continue;
      const MatX& dp = joint ? ev.d_joints_d_pose : ev.d_points_d_pose;
      const MatX& db = joint ? ev.d_joints_d_betas : ev.d_points_d_betas;
      if (first)
        out.d_pose.middleRows(3 * k, 3).noalias() = t.weight * dp.middleRows(3 * r, 3);
      else
        out.d_pose.middleRows(3 * k, 3).noalias() += t.weight * dp.middleRows(3 * r, 3);
      first = false;
      if (with_betas && db.cols() > 0) out.d_betas.block(3 * k, 0, 3, nb) += t.weight * db.middleRows(3 * r, 3);
      if (!t.has_offset) continue;
      if (with_betas && t.group >= 0)
        out.d_betas.block<3, 3>(3 * k, nb + 3 * t.group) += t.weight * q * t.mirror.asDiagonal();
      // The offset turns with its frame: d(Q_f o)/d theta_a,i = W_a e_i x (Q_f o)
      // for the frame joint and each of its ancestors (those with columns); the
      // shape does not move it.
      const Eigen::Vector3d qo = q * offset;
      for (int a : t.frame_chain) {
        const int c0 = cols[static_cast<size_t>(a)];
        if (c0 < 0) continue;
        for (int i = 0; i < 3; ++i)
          out.d_pose.block<3, 1>(3 * k, c0 + i) += t.weight * ev.angular[static_cast<size_t>(a)].col(i).cross(qo);
      }
    }
  }
}

}  // namespace mvfit::fit
