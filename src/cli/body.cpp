#include "body.hpp"

#include <cmath>
#include <limits>

namespace mvcli {

BodyEval::BodyEval(const mvfit_model* model, const mvfit_layout* layout) : model_(model) {
  nv_ = mvfit_model_num_vertices(model);
  nb_ = mvfit_model_num_betas(model);
  size_t nf = 0;
  check(mvfit_model_faces(model, nullptr, 0, &nf), kInternal, "model faces");
  faces_.resize(3 * nf);
  check(mvfit_model_faces(model, faces_.data(), faces_.size(), &nf), kInternal, "model faces");
  uint32_t ne = 0, k = 0;
  check(mvfit_layout_num_edges(&ne, layout), kInternal, "layout");
  edges_.resize(2 * ne);
  check(mvfit_layout_edges(edges_.data(), ne, &ne, layout), kInternal, "layout edges");
  check(mvfit_layout_num_keypoints(&k, layout), kInternal, "layout");
  attach_.resize(k);
  for (uint32_t i = 0; i < k; ++i) {
    uint32_t nt = 0;
    mvfit_layout_attachment(nullptr, 0, &nt, layout, i);  // count query
    std::vector<mvfit_attach_term> terms(nt);
    check(mvfit_layout_attachment(terms.data(), nt, &nt, layout, i), kInternal, "layout attachment");
    for (const auto& t : terms) {
      Term term{t.joint, -1, t.coef};
      if (t.joint < 0) {
        int32_t li = -1, v = -1;
        if (mvfit_model_landmark_find(model, t.landmark, &li) != 0 ||
            mvfit_model_landmark_vertex(model, li, &v) != 0) {
          attach_[i].clear();  // unattached: the model lacks this landmark
          break;
        }
        term.vertex = v;
      }
      attach_[i].push_back(term);
    }
  }
}

void BodyEval::evaluate(const Params& p, std::vector<double>* vertices, std::vector<double>* joints,
                        std::vector<double>* keypoints) const {
  std::vector<double> v(3 * static_cast<size_t>(nv_)), j(72);
  check(mvfit_model_forward(model_, p.betas.data(), p.betas.size(), p.pose.data(), p.trans.data(),
                            v.data(), v.size(), j.data(), j.size()),
        kInternal, "model forward");
  if (keypoints) {
    keypoints->assign(3 * attach_.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; i < attach_.size(); ++i) {
      if (attach_[i].empty()) continue;
      double acc[3] = {0, 0, 0};
      for (const Term& t : attach_[i]) {
        const double* src = t.joint >= 0 ? &j[3 * t.joint] : &v[3 * t.vertex];
        for (int c = 0; c < 3; ++c) acc[c] += t.coef * src[c];
      }
      for (int c = 0; c < 3; ++c) (*keypoints)[3 * i + c] = acc[c];
    }
  }
  if (vertices) *vertices = std::move(v);
  if (joints) *joints = std::move(j);
}

}  // namespace mvcli
