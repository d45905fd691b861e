// Cross-view person selection (see select_person.hpp for the algorithm).
#include "core/triangulate/select_person.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.hpp"

namespace mvfit {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double>& v) {
  if (v.empty()) return kNaN;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  double hi = v[m];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
}

// Median distance (m) between triangulated points and the previous frame's.
double track_distance(const std::vector<TriPoint>& X, const Selection* prev) {
  if (!prev || !prev->found()) return 0;
  std::vector<double> d;
  for (size_t k = 0; k < X.size() && k < prev->points.size(); ++k)
    if (X[k].status == TriStatus::ok && prev->points[k].allFinite())
      d.push_back((X[k].X - prev->points[k]).norm());
  return d.empty() ? 0 : median(d);
}

}  // namespace

void SelectOptions::validate() const {
  if (!(max_error_px > 0) || !std::isfinite(max_error_px))
    fail(Errc::inval, "select options: max_error_px must be finite and > 0");
  if (min_keypoints < 1) fail(Errc::inval, "select options: min_keypoints must be >= 1");
  if (max_seeds < 1) fail(Errc::inval, "select options: max_seeds must be >= 1");
  if (!(track_px_per_m >= 0) || !std::isfinite(track_px_per_m))
    fail(Errc::inval, "select options: track_px_per_m must be finite and >= 0");
  triangulation.validate();
}

void fill_frame(const std::vector<ViewPeople>& views, const std::vector<int>& choice,
                int num_keypoints, double* out) {
  const size_t stride = 3 * static_cast<size_t>(num_keypoints);
  for (size_t v = 0; v < views.size(); ++v) {
    double* dst = out + v * stride;
    const int c = v < choice.size() ? choice[v] : -1;
    if (c >= 0 && c < static_cast<int>(views[v].size()) &&
        views[v][static_cast<size_t>(c)].keypoints.size() == stride)
      std::copy_n(views[v][static_cast<size_t>(c)].keypoints.data(), stride, dst);
    else
      std::fill_n(dst, stride, 0.0);
  }
}

static TriangulateOptions plain(TriangulateOptions t) {
  t.robust = false;  // selection must see disagreement, not hide it
  return t;
}

PersonSelector::PersonSelector(const Rig& rig, int num_keypoints, const SelectOptions& options)
    : tri_(rig, plain(options.triangulation)), robust_(rig, options.triangulation), k_(num_keypoints),
      opts_(options) {
  opts_.validate();
  if (num_keypoints <= 0) fail(Errc::inval, "person selection: num_keypoints must be > 0");
  frame_.assign(static_cast<size_t>(rig.size()) * 3 * static_cast<size_t>(k_), 0.0);
}

void PersonSelector::triangulate(const std::vector<ViewPeople>& views,
                                 const std::vector<int>& choice, std::vector<TriPoint>& out) {
  fill_frame(views, choice, k_, frame_.data());
  out.resize(static_cast<size_t>(k_));
  tri_.run(frame_.data(), k_, out.data());
}

// Median over keypoints of the pixel distance between p's detections in `view`
// and the projections of the triangulated points; *n = keypoints compared.
double PersonSelector::view_error(int view, const Person2D& p, const std::vector<TriPoint>& X,
                                  int* n) const {
  std::vector<double> e;
  const double cmin = opts_.triangulation.min_confidence;
  for (int k = 0; k < k_; ++k) {
    const double* o = &p.keypoints[3 * static_cast<size_t>(k)];
    if (X[static_cast<size_t>(k)].status != TriStatus::ok || !(o[2] >= cmin) || !(o[2] > 0)) continue;
    e.push_back(tri_.reprojection_error(view, X[static_cast<size_t>(k)].X, o[0], o[1]));
  }
  *n = static_cast<int>(e.size());
  return median(e);
}

double PersonSelector::set_error(const std::vector<ViewPeople>& views,
                                 const std::vector<int>& choice, const std::vector<TriPoint>& X,
                                 int* n) const {
  std::vector<double> e;
  const double cmin = opts_.triangulation.min_confidence;
  for (size_t v = 0; v < choice.size(); ++v) {
    if (choice[v] < 0) continue;
    const Person2D& p = views[v][static_cast<size_t>(choice[v])];
    for (int k = 0; k < k_; ++k) {
      const double* o = &p.keypoints[3 * static_cast<size_t>(k)];
      if (X[static_cast<size_t>(k)].status != TriStatus::ok || !(o[2] >= cmin) || !(o[2] > 0)) continue;
      e.push_back(tri_.reprojection_error(static_cast<int>(v), X[static_cast<size_t>(k)].X, o[0], o[1]));
    }
  }
  *n = 0;
  for (const TriPoint& t : X) *n += t.status == TriStatus::ok;
  return median(e);
}

// The robust mode starts from the plain solve and keeps it unless a view is
// beyond the threshold (or the solve failed other than as degenerate): only
// those keypoints are solved again, robustly, from the chosen frame (frame_).
void PersonSelector::make_robust(std::vector<TriPoint>& tri) {
  const std::ptrdiff_t stride = 3 * static_cast<std::ptrdiff_t>(k_);
  const double thr = opts_.triangulation.robust_threshold_px;
  for (int k = 0; k < k_; ++k) {
    TriPoint& p = tri[static_cast<size_t>(k)];
    if (p.status == TriStatus::missing || p.status == TriStatus::degenerate) continue;
    bool keep = p.status == TriStatus::ok;
    for (int v = 0; keep && v < tri_.num_views(); ++v) {
      if (!(p.view_mask >> v & 1)) continue;
      const double* o = &frame_[static_cast<size_t>(v * stride + 3 * k)];
      keep = !(tri_.reprojection_error(v, p.X, o[0], o[1]) > thr);
    }
    if (!keep) p = robust_.triangulate_keypoint(&frame_[3 * static_cast<size_t>(k)], stride);
  }
}

Selection PersonSelector::select(const std::vector<ViewPeople>& views, const Selection* previous,
                                  bool with_tri) {
  const int nv = tri_.num_views();
  if (static_cast<int>(views.size()) != nv)
    fail(Errc::inval, "person selection: " + std::to_string(views.size()) + " views for a rig of " +
                          std::to_string(nv) + " cameras");
  for (int v = 0; v < nv; ++v)
    for (size_t c = 0; c < views[v].size(); ++c)
      if (views[v][c].keypoints.size() != 3 * static_cast<size_t>(k_))
        fail(Errc::shape, "person selection: view " + std::to_string(v) + " candidate " +
                              std::to_string(c) + " has " +
                              std::to_string(views[v][c].keypoints.size() / 3) + " keypoints, expected " +
                              std::to_string(k_));
  const Selection* prev = opts_.track ? previous : nullptr;

  // 1. Seeds: consistent pairs of candidates in pairs of views.
  struct Seed {
    std::vector<int> choice;
    double cost;
    std::vector<TriPoint> X;  // the pair's triangulation, where growth starts
  };
  std::vector<Seed> seeds;
  std::vector<TriPoint> X;
  std::vector<int> choice(static_cast<size_t>(nv), -1);
  for (int a = 0; a < nv; ++a)
    for (int b = a + 1; b < nv; ++b)
      for (size_t i = 0; i < views[a].size(); ++i)
        for (size_t j = 0; j < views[b].size(); ++j) {
          std::fill(choice.begin(), choice.end(), -1);
          choice[a] = static_cast<int>(i);
          choice[b] = static_cast<int>(j);
          triangulate(views, choice, X);
          int n = 0;
          const double err = set_error(views, choice, X, &n);
          if (n < opts_.min_keypoints || !(err <= opts_.max_error_px)) continue;
          seeds.push_back({choice, err + opts_.track_px_per_m * track_distance(X, prev), X});
        }
  std::sort(seeds.begin(), seeds.end(), [](const Seed& s, const Seed& t) { return s.cost < t.cost; });
  if (static_cast<int>(seeds.size()) > opts_.max_seeds) seeds.resize(static_cast<size_t>(opts_.max_seeds));

  // 2. Grow each seed greedily; 3. keep the set with most views, then lowest cost.
  Selection best;
  best.person.assign(static_cast<size_t>(nv), -1);
  best.error_px = kNaN;
  best.points.assign(static_cast<size_t>(k_), Eigen::Vector3d::Constant(kNaN));
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<std::vector<int>> visited;  // every set a growth went through
  auto seen = [&](const std::vector<int>& ch) {
    if (std::find(visited.begin(), visited.end(), ch) != visited.end()) return true;
    visited.push_back(ch);
    return false;
  };
  for (Seed& s : seeds) {
    std::vector<int> ch = s.choice;
    if (seen(ch)) continue;
    X.swap(s.X);
    bool merged = false;  // reached an earlier growth's set
    for (;;) {
      int bv = -1, bc = -1;
      double be = opts_.max_error_px;
      for (int v = 0; v < nv; ++v) {
        if (ch[static_cast<size_t>(v)] >= 0) continue;
        for (size_t c = 0; c < views[v].size(); ++c) {
          int n = 0;
          const double e = view_error(v, views[v][c], X, &n);
          if (n >= opts_.min_keypoints && e <= be) be = e, bv = v, bc = static_cast<int>(c);
        }
      }
      if (bv < 0) break;
      ch[static_cast<size_t>(bv)] = bc;
      if ((merged = seen(ch))) break;
      triangulate(views, ch, X);
    }
    if (merged) continue;
    int n = 0;
    const double err = set_error(views, ch, X, &n);
    const int used = static_cast<int>(std::count_if(ch.begin(), ch.end(), [](int c) { return c >= 0; }));
    const double cost = err + opts_.track_px_per_m * track_distance(X, prev);
    if (used > best.views_used || (used == best.views_used && cost < best_cost)) {
      best.person = ch;
      best.views_used = used;
      best.keypoints_triangulated = n;
      best.error_px = err;
      for (int k = 0; k < k_; ++k)
        best.points[static_cast<size_t>(k)] = X[static_cast<size_t>(k)].status == TriStatus::ok
                                                  ? X[static_cast<size_t>(k)].X
                                                  : Eigen::Vector3d::Constant(kNaN);
      best.tri = X;
      best_cost = cost;
    }
  }
  if (!with_tri) return best;
  fill_frame(views, best.person, k_, frame_.data());
  if (!best.found()) {  // nobody: the frame is all missing, as a triangulator sees it
    best.tri.resize(static_cast<size_t>(k_));
    tri_.run(frame_.data(), k_, best.tri.data());
  } else if (opts_.triangulation.robust) {
    make_robust(best.tri);
  }
  return best;
}

std::vector<Selection> select_sequence(const KeypointSequence& seq, const Rig& rig,
                                       const SelectOptions& options) {
  if (rig.size() != seq.num_views())
    fail(Errc::inval, "person selection: the rig has " + std::to_string(rig.size()) +
                          " cameras, the keypoints " + std::to_string(seq.num_views()) + " views");
  PersonSelector sel(rig, seq.num_keypoints, options);
  std::vector<Selection> out;
  out.reserve(static_cast<size_t>(seq.num_frames()));
  const Selection* prev = nullptr;
  for (int f = 0; f < seq.num_frames(); ++f) {
    out.push_back(sel.select(seq.people[static_cast<size_t>(f)], prev));
    if (out.back().found()) prev = &out.back();
  }
  return out;
}

}  // namespace mvfit
