#include "multi_track.hpp"

#include <algorithm>
#include <map>
#include <memory>

namespace mvcli {
namespace {

struct TrackerFree { void operator()(mvfit_tracker* t) const { mvfit_tracker_free(t); } };

// Frames read and tracked at a time; the tracker's frames before a range are
// released once it is done. Far longer than a tentative track lives
// (min_hits_two_views frames), so no frame a track may still need goes.
constexpr size_t kRange = 256;

// Copies, for every confirmed track, the detections of the frames since the
// last copy up to its last observation (a frame already released is a gap: it
// was not observed, else it had been copied).
void collect(mvfit_tracker* tp, size_t V, std::map<int32_t, Person>& seen, std::map<int32_t, size_t>& next) {
  size_t n = 0;
  check(mvfit_tracker_ids(nullptr, 0, &n, tp), kInternal, "person tracking");
  std::vector<int32_t> ids(n);
  check(mvfit_tracker_ids(ids.data(), n, &n, tp), kInternal, "person tracking");
  std::vector<int32_t> det(V);
  for (int32_t id : ids) {
    mvfit_track_info info;
    info.version = MVFIT_TRACK_INFO_VERSION;
    check(mvfit_tracker_track(&info, tp, id), kInternal, "person tracking");
    Person& p = seen[id];
    if (!next.count(id)) {
      p.id = id;
      p.first = info.first_frame;
      next[id] = info.first_frame;
    }
    for (size_t& t = next[id]; t <= info.last_seen; ++t) {
      const int rc = mvfit_tracker_track_detections(det.data(), V, &n, tp, id, t);
      if (rc == MVFIT_ENODATA) std::fill(det.begin(), det.end(), -1);
      else check(rc, kInternal, "person tracking");
      p.det.insert(p.det.end(), det.begin(), det.end());
      p.observed += std::any_of(det.begin(), det.end(), [](int32_t d) { return d >= 0; });
    }
  }
}

}  // namespace

std::vector<double> person_frame(const Person& p, mvfit_keypoint_sequence* seq, size_t i, size_t f) {
  const size_t V = p.cap.cameras.size(), K = static_cast<size_t>(p.cap.num_keypoints);
  std::vector<double> kp(V * K * 3, 0.0);
  for (size_t v = 0; v < V; ++v)
    if (const int32_t d = p.det[f * V + v]; d >= 0)
      check(mvfit_keypoint_sequence_person(&kp[v * K * 3], K * 3, seq, i, v, static_cast<uint32_t>(d)), kInternal,
            "keypoints");
  return kp;
}

std::vector<Person> track_people(const FitArgs& a, const mvfit_rig* rig, const Capture& streamed, double fps) {
  const size_t V = streamed.cameras.size(), K = static_cast<size_t>(streamed.num_keypoints);
  const size_t T = streamed.frame_numbers.size();
  mvfit_triangulate_options tri = MVFIT_TRIANGULATE_OPTIONS_INIT;
  tri.min_confidence = a.in.min_confidence;
  tri.robust = a.in.robust ? 1 : 0;
  mvfit_tracker_options to = MVFIT_TRACKER_OPTIONS_INIT;
  to.fit = 0;  // association and tracking; each person is fitted by the pipeline
  to.num_keypoints = static_cast<uint32_t>(K);
  to.fps = fps;
  to.max_people = static_cast<uint32_t>(a.in.max_people);
  to.triangulation = &tri;
  mvfit_tracker* tp = nullptr;
  check(mvfit_tracker_new(&tp, rig, nullptr, &to), kUsage, "person tracking");
  std::unique_ptr<mvfit_tracker, TrackerFree> tracker(tp);
  std::map<int32_t, Person> seen;
  std::map<int32_t, size_t> next;  // per id: the next frame to copy
  std::vector<double> kp, one(K * 3);
  std::vector<size_t> counts(V);
  for (size_t first = 0; first < T; first += kRange) {
    const size_t count = std::min(kRange, T - first);
    mvfit_keypoint_sequence* s = nullptr;
    check_read(mvfit_keypoint_index_read(&s, streamed.index.get(), streamed.index_first + first, count), a.in, streamed);
    SequencePtr seq(s);
    for (size_t f = 0; f < count; ++f) {
      check_interrupted();
      kp.clear();
      for (size_t v = 0; v < V; ++v) {
        uint32_t n = 0;
        check(mvfit_keypoint_sequence_num_people(&n, s, f, v), kInternal, "keypoints");
        counts[v] = n;
        for (uint32_t p = 0; p < n; ++p) {
          check(mvfit_keypoint_sequence_person(one.data(), one.size(), s, f, v, p), kInternal, "keypoints");
          kp.insert(kp.end(), one.begin(), one.end());
        }
      }
      check(mvfit_tracker_add_frame(nullptr, tp, kp.data(), counts.data(), V, K), kInternal, "person tracking");
    }
    collect(tp, V, seen, next);
    check(mvfit_tracker_release(tp, first + count), kInternal, "person tracking");
  }
  std::vector<Person> people;
  for (auto& [id, p] : seen) {
    if (a.in.person != "all" && std::to_string(id) != a.in.person) continue;
    p.cap = streamed;
    p.cap.index.reset();
    p.cap.frame_numbers.assign(streamed.frame_numbers.begin() + static_cast<long>(p.first),
                               streamed.frame_numbers.begin() + static_cast<long>(p.first + p.det.size() / V));
    people.push_back(std::move(p));
  }
  if (people.empty() && a.in.person != "all") {
    std::string known;
    for (const auto& [id, p] : seen) known += (known.empty() ? "" : ", ") + std::to_string(id);
    die(kInput, "--person " + a.in.person + ": no such person (ids: " + (known.empty() ? "none" : known) + ")");
  }
  // The main person first: the one seen in the most frames (ties: the lower id).
  std::stable_sort(people.begin(), people.end(), [](const Person& x, const Person& y) { return x.observed > y.observed; });
  for (size_t i = 1; i < people.size(); ++i) people[i].folder = "people/" + std::to_string(people[i].id);
  return people;
}

void serve(Person& p, const Capture& streamed, const InputArgs& in) {
  const Person* pp = &p;
  const std::shared_ptr<mvfit_keypoint_index> index = streamed.index;
  const size_t base = streamed.index_first + p.first;
  p.cap.source = [pp, index, base, &in, &streamed](size_t first, size_t count) {
    mvfit_keypoint_sequence* s = nullptr;
    check_read(mvfit_keypoint_index_read(&s, index.get(), base + first, count), in, streamed);
    SequencePtr seq(s);
    std::vector<std::vector<double>> out(count);
    for (size_t i = 0; i < count; ++i) out[i] = person_frame(*pp, s, i, first + i);
    return out;
  };
}

}  // namespace mvcli
