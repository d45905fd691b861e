#include "layout_variants.hpp"

#include <string>
#include <vector>

namespace shelf {

LayoutH with_term_offset(const mvfit_layout* base, const std::vector<TermEdit>& edits, double lateral,
                         double up, double forward, double weight) {
  uint32_t k = 0, ne = 0;
  check(mvfit_layout_num_keypoints(&k, base), "layout");
  check(mvfit_layout_num_edges(&ne, base), "layout");
  std::vector<int32_t> edges(2 * ne);
  check(mvfit_layout_edges(edges.data(), ne, &ne, base), "layout edges");
  std::vector<const char*> names(k);
  std::vector<double> weights(k);
  std::vector<uint32_t> counts(k);
  std::vector<mvfit_attach_term> terms;
  std::vector<mvfit_attach_offset> offsets;
  for (uint32_t i = 0; i < k; ++i) {
    check(mvfit_layout_keypoint_name(&names[i], base, i), "layout");
    check(mvfit_layout_weight(&weights[i], base, i), "layout");
    uint32_t nt = 0;
    mvfit_layout_attachment(nullptr, 0, &nt, base, i);
    std::vector<mvfit_attach_term> t(nt);
    check(mvfit_layout_attachment(t.data(), nt, &nt, base, i), "attachment");
    std::vector<mvfit_attach_offset> o(nt);
    size_t no = 0;
    check(mvfit_layout_attachment_offsets(o.data(), nt, &no, base, i), "offsets");
    for (uint32_t q = 0; q < nt; ++q) {
      const bool has_offset = o[q].frame_joint >= 0 || o[q].offset[0] != 0 || o[q].offset[1] != 0 ||
                              o[q].offset[2] != 0;
      for (const TermEdit& e : edits)
        if (t[q].joint == e.joint && has_offset) {
          o[q].frame_joint = e.frame;
          o[q].offset[0] = e.side * lateral;
          o[q].offset[1] = up;
          o[q].offset[2] = forward;
          if (weight > 0) weights[i] = weight;
        }
    }
    counts[i] = nt;
    terms.insert(terms.end(), t.begin(), t.end());
    offsets.insert(offsets.end(), o.begin(), o.end());
  }
  mvfit_layout_desc d;
  check(mvfit_layout_desc_init(&d, MVFIT_LAYOUT_DESC_VERSION), "desc");
  d.num_keypoints = k;
  d.name = mvfit_layout_name(base);
  d.keypoint_names = names.data();
  d.weights = weights.data();
  d.term_counts = counts.data();
  d.terms = terms.data();
  d.num_edges = ne;
  d.edges = edges.data();
  d.term_offsets = offsets.data();
  mvfit_layout* l = nullptr;
  check(mvfit_layout_new_custom(&l, &d), "layout variant");
  return LayoutH(l);
}

}  // namespace shelf
