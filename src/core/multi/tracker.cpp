// 3D tracking with stable ids (see tracker.hpp).
#include "core/multi/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.hpp"
#include "core/multi/hungarian.hpp"

namespace mvfit::multi {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxExtrapolation = 10;  // frames of constant velocity at most (a guess only gets worse)

double median_of(std::vector<double>& v) {
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  if (v.size() % 2) return v[m];
  return 0.5 * (v[m] + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
}

Eigen::Vector3d median_point(const std::vector<Eigen::Vector3d>& p) {
  std::vector<double> c[3];
  for (const Eigen::Vector3d& x : p)
    for (int a = 0; a < 3; ++a) c[a].push_back(x(a));
  return {median_of(c[0]), median_of(c[1]), median_of(c[2])};
}

}  // namespace

void TrackOptions::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!pos(fps)) fail(Errc::inval, "tracking: fps must be finite and > 0");
  if (!pos(gate_m)) fail(Errc::inval, "tracking: gate_m must be finite and > 0");
  if (!pos(tentative_gate_m)) fail(Errc::inval, "tracking: tentative_gate_m must be finite and > 0");
  if (!(std::isfinite(max_speed_mps) && max_speed_mps >= 0)) fail(Errc::inval, "tracking: max_speed_mps must be finite and >= 0");
  if (max_missed < 0) fail(Errc::inval, "tracking: max_missed must be >= 0");
  if (min_hits < 1) fail(Errc::inval, "tracking: min_hits must be >= 1");
  if (min_hits_two_views < 1) fail(Errc::inval, "tracking: min_hits_two_views must be >= 1");
  if (max_people < 0) fail(Errc::inval, "tracking: max_people must be >= 0");
}

Tracker::Tracker(int num_keypoints, const TrackOptions& options) : k_(num_keypoints), opts_(options) {
  if (num_keypoints <= 0) fail(Errc::inval, "tracking: the number of keypoints must be > 0");
  opts_.validate();
}

const Track* Tracker::find(int uid) const {
  for (const Track& t : tracks_)
    if (t.uid == uid) return &t;
  return nullptr;
}

double Tracker::distance(const Track& t, const std::vector<TriPoint>& p, int frame) const {
  std::vector<double> d;
  std::vector<Eigen::Vector3d> pred, obs;
  for (int k = 0; k < k_; ++k) {
    const Eigen::Vector3d& x = t.points[static_cast<size_t>(k)];
    if (!x.allFinite()) continue;
    const int dt = std::min(frame - t.seen[static_cast<size_t>(k)], kMaxExtrapolation);
    const Eigen::Vector3d q = x + t.velocity * dt;
    pred.push_back(q);
    const TriPoint& o = p[static_cast<size_t>(k)];
    if (o.status != TriStatus::ok) continue;
    obs.push_back(o.X);
    d.push_back((o.X - q).norm());
  }
  if (d.size() >= 3) return median_of(d);
  // Too few keypoints in common: compare the median points.
  std::vector<Eigen::Vector3d> all;
  for (const TriPoint& o : p)
    if (o.status == TriStatus::ok) all.push_back(o.X);
  if (all.empty() || pred.empty()) return kInf;
  return (median_point(all) - median_point(pred)).norm();
}

void Tracker::observe(Track& t, const std::vector<TriPoint>& p, int views, int frame) {
  t.max_views = std::max(t.max_views, views);
  std::vector<double> v[3];
  for (int k = 0; k < k_; ++k) {
    const TriPoint& o = p[static_cast<size_t>(k)];
    if (o.status != TriStatus::ok) continue;
    Eigen::Vector3d& x = t.points[static_cast<size_t>(k)];
    if (x.allFinite()) {
      const Eigen::Vector3d vel = (o.X - x) / (frame - t.seen[static_cast<size_t>(k)]);
      for (int a = 0; a < 3; ++a) v[a].push_back(vel(a));
    }
    x = o.X;
    t.seen[static_cast<size_t>(k)] = frame;
  }
  if (!v[0].empty()) {
    const Eigen::Vector3d vo(median_of(v[0]), median_of(v[1]), median_of(v[2]));
    t.velocity = t.observations <= 1 ? vo : Eigen::Vector3d(0.5 * (t.velocity + vo));
  }
  t.observations++;
  t.hits++;
  t.misses = 0;
  t.last_frame = frame;
}

std::vector<int> Tracker::update(const std::vector<const std::vector<TriPoint>*>& people, const std::vector<int>& views,
                                 int frame) {
  if (frame <= last_frame_)
    fail(Errc::inval, "tracking: frame " + std::to_string(frame) + " after frame " + std::to_string(last_frame_));
  for (size_t i = 0; i < people.size(); ++i)
    if (!people[i] || static_cast<int>(people[i]->size()) != k_)
      fail(Errc::shape, "tracking: person " + std::to_string(i) + " does not have " + std::to_string(k_) + " keypoints");
  if (!views.empty() && views.size() != people.size())
    fail(Errc::shape, "tracking: " + std::to_string(views.size()) + " view counts for " + std::to_string(people.size()) +
                          " people");
  auto views_of = [&](size_t p) { return views.empty() ? 3 : views[p]; };
  last_frame_ = frame;
  ended_.clear();
  confirmed_now_.clear();
  const size_t T = tracks_.size(), P = people.size();
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(T), static_cast<Eigen::Index>(P));
  for (size_t t = 0; t < T; ++t) {
    const Track& tr = tracks_[t];
    // A tentative track has no velocity before its second frame: allow for max_speed then.
    const double gate = tr.confirmed() ? opts_.gate_m + opts_.max_speed_mps * (frame - tr.last_frame - 1) / opts_.fps
                                       : opts_.tentative_gate_m + (tr.observations == 1 ? opts_.max_speed_mps / opts_.fps : 0.0);
    for (size_t p = 0; p < P; ++p)
      cost(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(p)) = distance(tr, *people[p], frame) / gate;
  }
  const std::vector<int> match = assign_min_cost(cost, 1.0);
  std::vector<int> uid(P, -1);
  std::vector<Track> live;
  for (size_t t = 0; t < T; ++t) {
    Track& tr = tracks_[t];
    if (match[t] >= 0) {
      observe(tr, *people[static_cast<size_t>(match[t])], views_of(static_cast<size_t>(match[t])), frame);
      uid[static_cast<size_t>(match[t])] = tr.uid;
      live.push_back(std::move(tr));
      continue;
    }
    tr.hits = 0;
    tr.misses++;
    if (!tr.confirmed() || tr.misses > opts_.max_missed) ended_.push_back(std::move(tr));
    else live.push_back(std::move(tr));
  }
  for (size_t p = 0; p < P; ++p) {
    if (uid[p] >= 0) continue;
    Track tr;
    tr.uid = next_uid_++;
    tr.points.assign(static_cast<size_t>(k_), Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    tr.seen.assign(static_cast<size_t>(k_), frame);
    tr.first_frame = frame;
    observe(tr, *people[p], views_of(p), frame);
    uid[p] = tr.uid;
    live.push_back(std::move(tr));
  }
  tracks_ = std::move(live);
  // Confirmation, oldest first, while max_people allows.
  int confirmed = static_cast<int>(std::count_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return t.confirmed(); }));
  std::vector<size_t> order(tracks_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return tracks_[a].uid < tracks_[b].uid; });
  for (size_t i : order) {
    Track& tr = tracks_[i];
    if (tr.confirmed() || tr.hits < (tr.max_views >= 3 ? opts_.min_hits : std::max(opts_.min_hits, opts_.min_hits_two_views)))
      continue;
    if (opts_.max_people > 0 && confirmed >= opts_.max_people) break;
    tr.id = next_id_++;
    confirmed++;
    confirmed_now_.push_back(tr.uid);
  }
  return uid;
}

}  // namespace mvfit::multi
