// Cross-view association of one frame (see associate.hpp).
#include "core/multi/associate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/multi/hungarian.hpp"

namespace mvfit::multi {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double median_of(std::vector<double>& v) {
  if (v.empty()) return kInf;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  if (v.size() % 2) return v[m];
  return 0.5 * (v[m] + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
}

bool observed(const double* q, double min_conf) {
  return std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) && q[2] > 0 && q[2] >= min_conf;
}

}  // namespace

void AssociateOptions::validate() const {
  affinity.validate();
  matching.validate();
  triangulation.validate();
  if (!(std::isfinite(join_px) && join_px > 0)) fail(Errc::inval, "association: join_px must be finite and > 0");
  if (!(std::isfinite(fragment_px) && fragment_px > 0)) fail(Errc::inval, "association: fragment_px must be finite and > 0");
  if (min_join < 1) fail(Errc::inval, "association: min_join must be >= 1");
  if (!(std::isfinite(merge_m) && merge_m >= 0)) fail(Errc::inval, "association: merge_m must be finite and >= 0");
  if (min_keypoints < 1) fail(Errc::inval, "association: min_keypoints must be >= 1");
  if (min_views < 2) fail(Errc::inval, "association: min_views must be >= 2");
}

Associator::Associator(const Rig& rig, const AssociateOptions& options)
    : tri_(rig, options.triangulation), affinity_(rig.cameras()), opts_(options), V_(rig.size()) {
  opts_.validate();
}

void Associator::set_options(const AssociateOptions& options) {
  options.validate();
  tri_.set_options(options.triangulation);
  opts_ = options;
}

void Associator::triangulate(Person& p) {
  p.points.resize(static_cast<size_t>(K_));
  tri_.run(p.kp2d.data(), K_, p.points.data());
  p.triangulated = 0;
  p.error_px = 0;
  for (const TriPoint& t : p.points)
    if (t.status == TriStatus::ok) {
      p.triangulated++;
      p.error_px += t.reproj_error_px;
    }
  p.error_px = p.triangulated ? p.error_px / p.triangulated : 0.0;
  p.views = static_cast<int>(std::count_if(p.detection.begin(), p.detection.end(), [](int d) { return d >= 0; }));
}

double Associator::error_to(const Person& p, const double* det, int view, int* n) const {
  thread_local std::vector<double> e;
  e.clear();
  const double cmin = opts_.triangulation.min_confidence;
  for (int k = 0; k < K_; ++k) {
    const double* q = det + 3 * k;
    if (p.points[static_cast<size_t>(k)].status != TriStatus::ok || !observed(q, cmin)) continue;
    e.push_back(tri_.reprojection_error(view, p.points[static_cast<size_t>(k)].X, q[0], q[1]));
  }
  *n = static_cast<int>(e.size());
  return median_of(e);
}

// Image box [u0, v0, u1, v1] of the observed keypoints of a detection, or of a
// person's points projected into view v, grown by `margin`; empty (u0 > u1)
// if there are none.
Eigen::Vector4d Associator::box_of(const double* det, double margin) const {
  Eigen::Vector4d b(kInf, kInf, -kInf, -kInf);
  for (int k = 0; k < K_; ++k) {
    const double* q = det + 3 * k;
    if (!observed(q, opts_.triangulation.min_confidence)) continue;
    b = Eigen::Vector4d(std::min(b(0), q[0]), std::min(b(1), q[1]), std::max(b(2), q[0]), std::max(b(3), q[1]));
  }
  return b + Eigen::Vector4d(-margin, -margin, margin, margin);
}

void Associator::project_boxes(const std::vector<Person>& people) {
  boxes_.assign(people.size() * static_cast<size_t>(V_), Eigen::Vector4d(kInf, kInf, -kInf, -kInf));
  for (size_t i = 0; i < people.size(); ++i)
    for (int v = 0; v < V_; ++v) {
      Eigen::Vector4d& b = boxes_[i * static_cast<size_t>(V_) + static_cast<size_t>(v)];
      for (const TriPoint& t : people[i].points) {
        Eigen::Vector2d px;
        if (t.status != TriStatus::ok || !tri_.camera(v).project(t.X, &px)) continue;
        b = Eigen::Vector4d(std::min(b(0), px.x()), std::min(b(1), px.y()), std::max(b(2), px.x()), std::max(b(3), px.y()));
      }
    }
}

// The person a left-over detection of view v matches best (lowest median
// reprojection error below join_px over >= min_join keypoints), or -1. dbox:
// the detection's box grown by join_px (people whose projection it misses are
// not compared: a frame of hundreds of false detections stays cheap).
int Associator::best_person(const std::vector<Person>& people, const double* det, const Eigen::Vector4d& dbox, int v,
                            double* err) const {
  int best = -1;
  double be = opts_.join_px;
  for (size_t i = 0; i < people.size(); ++i) {
    const Eigen::Vector4d& pb = boxes_[i * static_cast<size_t>(V_) + static_cast<size_t>(v)];
    if (pb(0) > dbox(2) || pb(2) < dbox(0) || pb(1) > dbox(3) || pb(3) < dbox(1)) continue;
    int n = 0;
    const double e = error_to(people[i], det, v, &n);
    if (n >= opts_.min_join && e < be) be = e, best = static_cast<int>(i);
  }
  if (err) *err = be;
  return best;
}

void Associator::complete(const Frame2D& f, std::vector<Person>& people, std::vector<char>& used) {
  const size_t stride = 3 * static_cast<size_t>(K_);
  std::vector<char> changed(people.size(), 0);
  project_boxes(people);
  // Joins: per view, the people lacking it against the detections left there
  // whose best match lacks it too (a fragment of someone seen in that view
  // must not complete another person who overlaps it in the image).
  for (int v = 0; v < V_; ++v) {
    std::vector<int> lack, left;
    for (size_t i = 0; i < people.size(); ++i)
      if (people[i].detection[static_cast<size_t>(v)] < 0) lack.push_back(static_cast<int>(i));
    if (lack.empty()) continue;
    for (int d = f.first[static_cast<size_t>(v)]; d < f.first[static_cast<size_t>(v) + 1]; ++d) {
      if (used[static_cast<size_t>(d)] || affinity_.keypoints_of(d) < opts_.min_join) continue;
      const int b = best_person(people, f.detection(d), box_of(f.detection(d), opts_.join_px), v, nullptr);
      if (b >= 0 && people[static_cast<size_t>(b)].detection[static_cast<size_t>(v)] < 0) left.push_back(d);
    }
    if (left.empty()) continue;
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(lack.size()), static_cast<Eigen::Index>(left.size()));
    for (size_t i = 0; i < lack.size(); ++i)
      for (size_t j = 0; j < left.size(); ++j) {
        int n = 0;
        const double e = error_to(people[static_cast<size_t>(lack[i])], f.detection(left[j]), v, &n);
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = n >= opts_.min_join ? e : kInf;
      }
    const std::vector<int> a = assign_min_cost(cost, opts_.join_px);
    for (size_t i = 0; i < lack.size(); ++i) {
      if (a[i] < 0) continue;
      Person& p = people[static_cast<size_t>(lack[i])];
      const int d = left[static_cast<size_t>(a[i])];
      p.detection[static_cast<size_t>(v)] = d;
      std::copy_n(f.detection(d), stride, p.kp2d.data() + static_cast<size_t>(v) * stride);
      used[static_cast<size_t>(d)] = 1;
      changed[static_cast<size_t>(lack[i])] = 1;
    }
  }
  for (size_t i = 0; i < people.size(); ++i)
    if (changed[i]) triangulate(people[i]);
  project_boxes(people);
  // Fragments and duplicates: a detection left in a view its best match has
  // fills that view's missing keypoints, when it matches within fragment_px
  // (and so does each keypoint the person has a point for).
  const double cmin = opts_.triangulation.min_confidence;
  std::fill(changed.begin(), changed.end(), 0);
  for (int v = 0; v < V_; ++v)
    for (int d = f.first[static_cast<size_t>(v)]; d < f.first[static_cast<size_t>(v) + 1]; ++d) {
      if (used[static_cast<size_t>(d)] || affinity_.keypoints_of(d) < opts_.min_join) continue;
      double err = 0;
      const int best = best_person(people, f.detection(d), box_of(f.detection(d), opts_.join_px), v, &err);
      if (best < 0 || people[static_cast<size_t>(best)].detection[static_cast<size_t>(v)] < 0 || !(err < opts_.fragment_px))
        continue;
      Person& p = people[static_cast<size_t>(best)];
      const double* src = f.detection(d);
      double* dst = p.kp2d.data() + static_cast<size_t>(v) * stride;
      for (int k = 0; k < K_; ++k) {
        const double* q = src + 3 * k;
        if (!observed(q, cmin) || observed(dst + 3 * k, cmin)) continue;
        const TriPoint& t = p.points[static_cast<size_t>(k)];
        if (t.status == TriStatus::ok && !(tri_.reprojection_error(v, t.X, q[0], q[1]) < opts_.fragment_px)) continue;
        std::copy_n(q, 3, dst + 3 * k);
      }
      p.fragments.push_back(d);
      used[static_cast<size_t>(d)] = 1;
      changed[static_cast<size_t>(best)] = 1;
    }
  for (size_t i = 0; i < people.size(); ++i)
    if (changed[i]) triangulate(people[i]);
}

void Associator::merge(std::vector<Person>& people) {
  const size_t stride = 3 * static_cast<size_t>(K_);
  for (bool again = true; again;) {
    again = false;
    for (size_t i = 0; i < people.size() && !again; ++i)
      for (size_t j = i + 1; j < people.size() && !again; ++j) {
        std::vector<double> d;
        for (int k = 0; k < K_; ++k) {
          const TriPoint &a = people[i].points[static_cast<size_t>(k)], &b = people[j].points[static_cast<size_t>(k)];
          if (a.status == TriStatus::ok && b.status == TriStatus::ok) d.push_back((a.X - b.X).norm());
        }
        if (static_cast<int>(d.size()) < opts_.min_join || !(median_of(d) < opts_.merge_m)) continue;
        // Keep the better observed one; take the other's views it lacks.
        const bool swap = people[j].views > people[i].views ||
                          (people[j].views == people[i].views && people[j].triangulated > people[i].triangulated);
        Person& keep = swap ? people[j] : people[i];
        Person& drop = swap ? people[i] : people[j];
        for (int v = 0; v < V_; ++v) {
          const size_t sv = static_cast<size_t>(v);
          if (drop.detection[sv] < 0) continue;
          if (keep.detection[sv] < 0) {
            keep.detection[sv] = drop.detection[sv];
            std::copy_n(drop.kp2d.data() + sv * stride, stride, keep.kp2d.data() + sv * stride);
          } else {
            keep.fragments.push_back(drop.detection[sv]);
          }
        }
        keep.fragments.insert(keep.fragments.end(), drop.fragments.begin(), drop.fragments.end());
        triangulate(keep);
        people.erase(people.begin() + static_cast<std::ptrdiff_t>(swap ? i : j));
        again = true;
      }
  }
}

std::vector<Person> Associator::run(const Frame2D& f, std::vector<int>* person_of, AssociateReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (f.num_views() != V_)
    fail(Errc::inval, "association: " + std::to_string(f.num_views()) + " views for a rig of " + std::to_string(V_) +
                          " cameras");
  if (f.num_keypoints <= 0) fail(Errc::shape, "association: the number of keypoints must be > 0");
  K_ = f.num_keypoints;
  const int N = f.total();
  const size_t stride = 3 * static_cast<size_t>(K_);
  AssociateReport rep;
  rep.detections = N;
  const Eigen::MatrixXd S = affinity_.compute(f, opts_.affinity);
  std::vector<int> view(static_cast<size_t>(N));
  for (int v = 0; v < V_; ++v)
    for (int d = f.first[static_cast<size_t>(v)]; d < f.first[static_cast<size_t>(v) + 1]; ++d)
      view[static_cast<size_t>(d)] = v;
  const std::vector<std::vector<int>> clusters = multiway_match(S, view, opts_.matching, &rep.matching);

  std::vector<Person> people;
  std::vector<char> used(static_cast<size_t>(N), 0);
  for (const std::vector<int>& c : clusters) {
    Person p;
    p.detection.assign(static_cast<size_t>(V_), -1);
    // One detection per view: the one agreeing best with the group's other views.
    std::vector<double> best(static_cast<size_t>(V_), -1.0);
    for (int i : c) {
      double s = 0;
      for (int j : c)
        if (view[static_cast<size_t>(j)] != view[static_cast<size_t>(i)]) s += S(i, j);
      const size_t v = static_cast<size_t>(view[static_cast<size_t>(i)]);
      if (s > best[v]) best[v] = s, p.detection[v] = i;
    }
    if (std::count_if(p.detection.begin(), p.detection.end(), [](int d) { return d >= 0; }) < 2) continue;
    p.kp2d.assign(static_cast<size_t>(V_) * stride, 0.0);
    for (int v = 0; v < V_; ++v)
      if (p.detection[static_cast<size_t>(v)] >= 0)
        std::copy_n(f.detection(p.detection[static_cast<size_t>(v)]), stride, p.kp2d.data() + static_cast<size_t>(v) * stride);
    triangulate(p);
    if (p.triangulated < opts_.min_keypoints) continue;
    for (int d : p.detection)
      if (d >= 0) used[static_cast<size_t>(d)] = 1;
    people.push_back(std::move(p));
  }
  complete(f, people, used);
  merge(people);
  people.erase(std::remove_if(people.begin(), people.end(),
                              [&](const Person& p) { return p.triangulated < opts_.min_keypoints || p.views < opts_.min_views; }),
               people.end());
  std::stable_sort(people.begin(), people.end(), [](const Person& a, const Person& b) {
    return a.views != b.views ? a.views > b.views : a.triangulated > b.triangulated;
  });
  std::vector<int> owner(static_cast<size_t>(N), -1);
  for (size_t i = 0; i < people.size(); ++i) {
    for (int d : people[i].detection)
      if (d >= 0) owner[static_cast<size_t>(d)] = static_cast<int>(i);
    for (int d : people[i].fragments) owner[static_cast<size_t>(d)] = static_cast<int>(i);
  }
  rep.assigned = static_cast<int>(std::count_if(owner.begin(), owner.end(), [](int o) { return o >= 0; }));
  if (person_of) *person_of = std::move(owner);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report) *report = rep;
  return people;
}

}  // namespace mvfit::multi
