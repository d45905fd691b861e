#include "body.hpp"

#include <cmath>
#include <limits>

namespace mvcli {

BodyEval::BodyEval(const mvfit_model* model, const mvfit_layout* layout) : model_(model), layout_(layout) {
  nv_ = mvfit_model_num_vertices(model);
  nb_ = mvfit_model_num_betas(model);
  nj_ = mvfit_model_num_joints(model);
  size_t nf = 0;
  check(mvfit_model_faces(model, nullptr, 0, &nf), kInternal, "model faces");
  faces_.resize(3 * nf);
  check(mvfit_model_faces(model, faces_.data(), faces_.size(), &nf), kInternal, "model faces");
  uint32_t ne = 0, k = 0;
  check(mvfit_layout_num_edges(&ne, layout), kInternal, "layout");
  edges_.resize(2 * ne);
  check(mvfit_layout_edges(edges_.data(), ne, &ne, layout), kInternal, "layout edges");
  check(mvfit_layout_num_keypoints(&k, layout), kInternal, "layout");
  nk_ = static_cast<int>(k);
}

void BodyEval::evaluate(const Params& p, std::vector<double>* vertices, std::vector<double>* joints,
                        std::vector<double>* keypoints) const {
  if (!p.pose.empty() && p.pose.size() != 3 * static_cast<size_t>(nj_))
    die(kInternal, "a pose of " + std::to_string(p.pose.size()) + " values for a model of " + std::to_string(nj_) +
                       " joints");
  if (vertices || joints) {
    std::vector<double> v(vertices ? 3 * static_cast<size_t>(nv_) : 0), j(3 * static_cast<size_t>(nj_));
    check(mvfit_model_forward(model_, p.betas.data(), p.betas.size(), p.pose.data(), p.trans.data(),
                              vertices ? v.data() : nullptr, v.size(), j.data(), j.size()),
          kInternal, "model forward");
    if (vertices) *vertices = std::move(v);
    if (joints) *joints = std::move(j);
  }
  if (keypoints) {
    keypoints->assign(3 * static_cast<size_t>(nk_), 0.0);
    size_t n = 0;
    check(mvfit_layout_keypoints(keypoints->data(), static_cast<size_t>(nk_), &n, layout_, model_, p.betas.data(),
                                 p.betas.size(), p.pose.data(), p.trans.data()),
          kInternal, "layout keypoints");
  }
}

}  // namespace mvcli
