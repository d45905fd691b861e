// core/layout's resolved targets -> the fitter's FitLayout.
#include "core/fit/fit_layout.hpp"
#include "core/layout/layout.hpp"
#include "core/layout/resolve.hpp"
#include "core/model/model.hpp"

namespace mvfit::fit {

FitLayout from_layout(const Layout& layout, const Model& model, bool quiet) {
  const ResolvedLayout r = resolve(layout, model, quiet);
  FitLayout out;
  out.name = layout.name;
  out.keypoints.resize(static_cast<size_t>(layout.size()));
  for (int k = 0; k < layout.size(); ++k) {
    FitKeypoint& fk = out.keypoints[k];
    fk.name = layout.keypoints[k];
    fk.weight = k < static_cast<int>(layout.weights.size()) ? layout.weights[k] : 1.0;
    fk.part = static_cast<int>(layout.part(k));
    const KeypointTarget& t = r.targets[k];
    if (!t.attached) continue;
    for (const TargetTerm& term : t.terms) {
      KeypointSource s;
      s.weight = term.coef;
      if (term.kind == TargetTerm::Kind::joint) {
        s.joint = term.index;
        s.offset = term.offset;
        s.frame = term.frame;
      } else
        s.vertex = term.index;
      fk.sources.push_back(s);
    }
  }
  for (const Edge& e : layout.edges) out.edges.push_back({e.parent, e.child});
  return out;
}

}  // namespace mvfit::fit
