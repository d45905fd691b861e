// Multi-person capture: association, tracking, one body per track (people.hpp).
#include "core/multi/people.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace mvfit::multi {

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const TrackFrame* PersonTrack::at(int frame) const {
  if (frames.empty() || frame < frames.front().frame || frame > frames.back().frame) return nullptr;
  return &frames[static_cast<size_t>(frame - frames.front().frame)];
}

TrackFrame* PersonTrack::at(int frame) {
  return const_cast<TrackFrame*>(static_cast<const PersonTrack*>(this)->at(frame));
}

void PeopleOptions::validate() const {
  associate.validate();
  track.validate();
  if (min_fit_keypoints < 3) fail(Errc::inval, "people: min_fit_keypoints must be >= 3");
  if (shape_frames < 0) fail(Errc::inval, "people: shape_frames must be >= 0");
  const std::string why = take.check();
  if (!why.empty()) fail(Errc::inval, "people: take options: " + why);
}

People::People(const Rig& rig, int num_keypoints, std::unique_ptr<FitSetup> setup, const PeopleOptions& options)
    : assoc_(rig, options.associate),
      tracker_(num_keypoints, options.track),
      setup_(std::move(setup)),
      cameras_(rig.cameras()),
      opts_(options),
      V_(rig.size()),
      k_(num_keypoints) {
  opts_.validate();
  if (setup_ && setup_->layout.size() != num_keypoints)
    fail(Errc::inval, "people: " + std::to_string(num_keypoints) + " keypoints, the fitter's layout has " +
                          std::to_string(setup_->layout.size()));
  if (setup_ && !setup_->model) fail(Errc::inval, "people: no model to fit");
  opts_.take.fps = opts_.track.fps;
}

People::~People() = default;

void People::set_take_options(const take::TakeOptions& o) {
  const std::string why = o.check();
  if (!why.empty()) fail(Errc::inval, "people: take options: " + why);
  opts_.take = o;
  for (auto& [uid, t] : tracks_)
    if (t->take) t->take->set_options(o);
}

void People::start_fitting(PersonTrack& t) {
  if (!setup_) return;
  fit::FitOptions fo = setup_->options;
  fo.shape_frames = opts_.shape_frames;
  t.fitter = std::make_unique<fit::Fitter>(*setup_->model, fo);
  t.fitter->set_layout(setup_->layout);
  t.fitter->set_pose_prior(setup_->prior);
  t.fitter->set_joint_limits(setup_->limits);
  if (opts_.keep_take)
    t.take = std::make_unique<take::Take>(setup_->model, setup_->layout, setup_->prior, cameras_, opts_.take,
                                          t.fitter->num_betas());
  t.take_first = t.take_end = t.frames.front().frame;
  for (TrackFrame& f : t.frames)
    if (f.observed) fit_frame(t, f);
}

// Once a track's shape is held, its fitter's stage 2 leans on the cheaper
// pre-solve (docs/BENCHMARKS.md, "Several people", 2026-12-17 22:30). On Shelf
// 11 % of the stage-2 pre-solves hit PRESOLVE_ITER (15) and Ipopt then crawled
// on for ~17 iterations at ~3x the cost of an LM one: with 4x the limit most
// converge and pass Ipopt's acceptable test. And Ipopt stops after 10
// iterations instead of 60: the solves that ran past 30 (27 of 889 fits, more
// than half of all of Ipopt's iterations) were frames the body cannot fit
// (mpjpe 3-10 cm: a fragment, a mixed-up detection), where the iterations past
// 10 lowered the objective by ~1 %; without them Shelf's PCP and mean errors
// are the same or better (one cell +0.1 mm). Only with the shape held: with
// the shape free a longer pre-solve walks the flat shape directions of a weak
// shape prior (test_fit_accuracy's priors x 0.001: shape error 5.05 -> 6.12 mm).
void People::hold_shape_options(PersonTrack& t) {
  t.held_options = true;
  fit::FitOptions o = t.fitter->options();
  if (o.presolve_iter > 0) o.presolve_iter = std::min(kHeldPresolveFactor * o.presolve_iter, 1000);
  o.max_iter_stage2 = std::min(o.max_iter_stage2, kHeldIpoptIter);
  t.fitter->set_options(o);
}

void People::fit_frame(PersonTrack& t, TrackFrame& f) {
  const int present = static_cast<int>(
      std::count_if(f.points.begin(), f.points.end(), [](const TriPoint& p) { return p.status == TriStatus::ok; }));
  if (present >= opts_.min_fit_keypoints) {
    MatX3 target(k_, 3);
    std::vector<double> conf(static_cast<size_t>(k_), 0.0);
    std::vector<uint64_t> mask(static_cast<size_t>(k_), 0);
    for (int k = 0; k < k_; ++k) {
      const TriPoint& p = f.points[static_cast<size_t>(k)];
      const bool ok = p.status == TriStatus::ok;
      target.row(k) = ok ? Eigen::RowVector3d(p.X.transpose()) : Eigen::RowVector3d::Zero();
      conf[static_cast<size_t>(k)] = ok ? p.confidence : 0.0;
      mask[static_cast<size_t>(k)] = ok ? p.view_mask : 0;
    }
    try {
      if (!t.held_options && t.fitter->shape_held()) hold_shape_options(t);
      f.fit = t.fitter->fit(target, conf);
      f.fit.view_mask = mask;  // the take sees only the views each keypoint's triangulation kept
      f.fitted = f.fit.ok();
    } catch (const Error& e) {
      if (e.code() != Errc::nodata) throw;
      f.fitted = false;
    }
  }
  if (!t.take) return;
  for (; t.take_end < f.frame; ++t.take_end) t.take->add_frame(nullptr, nullptr, true);  // gaps
  t.take->add_frame(f.fitted ? &f.fit : nullptr, f.fitted ? f.kp2d.data() : nullptr, setup_->options.use_confidence);
  t.take_end = f.frame + 1;
}

PeopleReport People::add_frame(const Frame2D& frame) {
  PeopleReport rep;
  std::vector<int> person_of;
  std::vector<Person> people = assoc_.run(frame, &person_of, &rep.association);
  rep.people = static_cast<int>(people.size());
  const auto t0 = std::chrono::steady_clock::now();
  const int now = frames_++;
  std::vector<const std::vector<TriPoint>*> pts;
  std::vector<int> views;
  for (const Person& p : people) pts.push_back(&p.points), views.push_back(p.views);
  const std::vector<int> uid = tracker_.update(pts, views, now);

  for (const Track& e : tracker_.ended()) {
    auto it = tracks_.find(e.uid);
    if (it == tracks_.end()) continue;
    if (e.confirmed()) it->second->live = false;
    else tracks_.erase(it);
  }
  const size_t keep_tentative = static_cast<size_t>(std::max(opts_.track.min_hits, opts_.track.min_hits_two_views));
  std::vector<PersonTrack*> observed(people.size(), nullptr);
  for (size_t i = 0; i < people.size(); ++i) {
    std::unique_ptr<PersonTrack>& slot = tracks_[uid[i]];
    if (!slot) {
      slot = std::make_unique<PersonTrack>();
      slot->uid = uid[i];
    }
    PersonTrack& t = *slot;
    for (int g = t.frames.empty() ? now : t.frames.back().frame + 1; g < now; ++g) {  // unseen frames: gaps
      TrackFrame gap;
      gap.frame = g;
      t.frames.push_back(std::move(gap));
    }
    TrackFrame f;
    f.frame = now;
    f.observed = true;
    f.detection = people[i].detection;
    for (size_t v = 0; v < f.detection.size(); ++v)  // the index within its view
      if (f.detection[v] >= 0) f.detection[v] -= frame.first[v];
    f.kp2d = std::move(people[i].kp2d);
    f.points = std::move(people[i].points);
    t.frames.push_back(std::move(f));
    t.last_seen = now;
    if (t.id < 0)  // a tentative track keeps just what confirmation needs
      while (t.frames.size() > keep_tentative) t.frames.pop_front();
    observed[i] = &t;
  }
  rep.ended = static_cast<int>(tracker_.ended().size());
  rep.tracking_seconds = since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  for (int u : tracker_.confirmed_now()) {  // fitted from their first frame held
    PersonTrack& t = *tracks_[u];
    t.id = tracker_.find(u)->id;
    rep.confirmed++;
    start_fitting(t);
    if (t.fitter)
      for (const TrackFrame& f : t.frames) rep.fits += f.observed, rep.fits_failed += f.observed && !f.fitted;
  }
  for (PersonTrack* t : observed) {
    if (t->id < 0) continue;
    rep.observed++;
    if (!t->fitter || std::find(tracker_.confirmed_now().begin(), tracker_.confirmed_now().end(), t->uid) !=
                          tracker_.confirmed_now().end())
      continue;
    TrackFrame& f = t->frames.back();
    fit_frame(*t, f);
    rep.fits++;
    rep.fits_failed += !f.fitted;
  }
  rep.fit_seconds = since(t1);

  assignment_.assign(static_cast<size_t>(frame.total()), -1);
  for (size_t d = 0; d < person_of.size(); ++d)
    if (person_of[d] >= 0) assignment_[d] = observed[static_cast<size_t>(person_of[d])]->id;
  return rep;
}

std::vector<int> People::ids() const {
  std::vector<int> out;
  for (const auto& [uid, t] : tracks_)
    if (t->id >= 0) out.push_back(t->id);
  std::sort(out.begin(), out.end());
  return out;
}

const PersonTrack* People::find(int id) const {
  if (id < 0) return nullptr;
  for (const auto& [uid, t] : tracks_)
    if (t->id == id) return t.get();
  return nullptr;
}

PersonTrack* People::find_mutable(int id) {
  PersonTrack* t = const_cast<PersonTrack*>(find(id));
  if (!t) fail(Errc::notfound, "no track with id " + std::to_string(id));
  return t;
}

std::vector<int> People::observed_ids() const {
  std::vector<int> out;
  for (const auto& [uid, t] : tracks_)
    if (t->id >= 0 && t->live && t->last_seen == frames_ - 1) out.push_back(t->id);
  std::sort(out.begin(), out.end());
  return out;
}

take::RefineReport People::refine(int id, int first, int last) {
  PersonTrack& t = *find_mutable(id);
  if (!t.take) fail(Errc::inval, "track " + std::to_string(id) + " has no take (no fitting, or takes disabled)");
  const int held = t.take_first + static_cast<int>(t.take->first_frame());
  const int a = std::max(first, held), b = std::min(last, t.take_end);
  if (a >= b)
    fail(Errc::inval, "track " + std::to_string(id) + ": frames [" + std::to_string(first) + ", " +
                          std::to_string(last) + ") hold nothing of its take [" + std::to_string(held) + ", " +
                          std::to_string(t.take_end) + ")");
  const take::RefineReport r = t.take->refine(static_cast<size_t>(a - t.take_first), static_cast<size_t>(b - t.take_first));
  for (int g = a; g < b; ++g)
    if (TrackFrame* f = t.at(g)) f->refined = true;
  return r;
}

fit::FitResult People::result(int id, int frame) {
  PersonTrack& t = *find_mutable(id);
  const TrackFrame* f = t.at(frame);
  if (!f) fail(Errc::nodata, "track " + std::to_string(id) + " holds no frame " + std::to_string(frame));
  if (f->refined && t.take && frame >= t.take_first + static_cast<int>(t.take->first_frame()) && frame < t.take_end)
    return t.take->result(static_cast<size_t>(frame - t.take_first));
  if (!f->fitted)
    fail(Errc::nodata, "track " + std::to_string(id) + " was not fitted in frame " + std::to_string(frame));
  return f->fit;
}

void People::release(int before) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    PersonTrack& t = *it->second;
    if (!t.live && t.last_seen < before) {
      it = tracks_.erase(it);
      continue;
    }
    while (!t.frames.empty() && t.frames.front().frame < before && t.id >= 0) t.frames.pop_front();
    if (t.take && before > t.take_first) t.take->release(static_cast<size_t>(std::min(before, t.take_end) - t.take_first));
    ++it;
  }
}

}  // namespace mvfit::multi
