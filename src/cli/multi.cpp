// mvfit fit with every person (the default; --person ID keeps one,
// --max-people N caps them): all detections go through mvfit_tracker
// (mvfit/multi.h: association across views and tracking with ids), then each
// tracked person runs the single-person pipeline on its own detections (own
// fitter, shape held, own take refinement). Outputs (docs/formats.md):
//  - the main person (seen in the most frames) as `mvfit fit --person auto`
//    writes it, at the top level (frames/, take.glb, summary.json);
//  - every other person the same under people/<id>/;
//  - keypoints3d/ and smpl/: EasyMocap's multi-person files, one entry per
//    person seen (fitted) in that frame, with its `id`;
//  - overlays/: every fitted person drawn, coloured by id.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <thread>

#include "commands.hpp"
#include "fit_pool.hpp"
#include "frame_source.hpp"
#include "offsets.hpp"
#include "overlays.hpp"
#include "pipeline.hpp"
#include "take_outputs.hpp"
#include "writers.hpp"

namespace mvcli {
namespace {

using json = nlohmann::ordered_json;

struct TrackerFree { void operator()(mvfit_tracker* t) const { mvfit_tracker_free(t); } };

struct Person {
  int32_t id = -1;
  size_t observed = 0;
  Capture cap;
  std::string folder;  // "" for the main person (top level), else people/<id>
  Summary summary;
  std::vector<FrameResult> results;  // in cap's frame order
};

// Distinct colours for ids 0, 1, ... (then repeating), away from the overlay's
// marker colours (yellow detections, red hollow ones, magenta model crosses).
const double kPalette[8][3] = {{0.47, 0.67, 1.0}, {1.0, 0.55, 0.2}, {0.35, 0.85, 0.4}, {0.6, 0.45, 1.0},
                               {0.75, 0.55, 0.35}, {0.3, 0.9, 0.9}, {0.2, 0.45, 0.75}, {0.8, 0.8, 0.8}};

json load_json(const std::string& path) {
  std::ifstream f(path);
  json j = json::parse(f, nullptr, false);
  if (j.is_discarded()) die(kInternal, path + ": cannot read back");
  return j;
}

void save_json(const std::string& path, const json& j, int indent = -1) {
  std::ofstream f(path);
  f << j.dump(indent) << "\n";
  f.close();
  if (!f) die(kOutput, path + ": cannot write");
}

// True when no view of any frame in --frames holds more than one detection:
// then there is one person at most and association has nothing to decide, so
// the single-person selection runs (results identical to --person auto, which
// also copes with a person that teleports, as the demo's synthetic takes do).
// Read a range at a time (cap is streamed: open_capture), so that a
// single-person take is never held whole.
// Every file is parsed to count its people, so the ranges are read on every
// core; the answer and any error are those of the first range (in frame order)
// with a crowded view or a reading error, as a serial scan would give.
bool single_person(const InputArgs& in, const Capture& cap, int threads) {
  constexpr size_t kRange = 256;
  const size_t F = cap.frame_numbers.size(), V = cap.cameras.size();
  const size_t ranges = (F + kRange - 1) / kRange;
  enum : char { kClean = 0, kCrowded = 1, kError = 2 };
  std::vector<char> outcome(ranges, kClean);
  std::vector<std::exception_ptr> errors(ranges);
  std::atomic<size_t> next{0};
  std::atomic<bool> settled{false};  // some range is not clean: later ones cannot matter
  auto scan = [&] {
    for (size_t r; !settled && (r = next++) < ranges;) {
      try {
        const size_t first = r * kRange, count = std::min(kRange, F - first);
        mvfit_keypoint_sequence* s = nullptr;
        check_read(mvfit_keypoint_index_read(&s, cap.index.get(), cap.index_first + first, count), in, cap);
        SequencePtr seq(s);
        for (size_t f = 0; f < count && !outcome[r]; ++f)
          for (size_t v = 0; v < V; ++v) {
            uint32_t n = 0;
            check(mvfit_keypoint_sequence_num_people(&n, s, f, v), kInternal, "keypoints");
            if (n > 1) outcome[r] = kCrowded;
          }
      } catch (...) {
        outcome[r] = kError;
        errors[r] = std::current_exception();
      }
      if (outcome[r]) settled = true;
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads && static_cast<size_t>(t) < ranges; ++t) helpers.emplace_back(scan);
  scan();
  for (std::thread& h : helpers) h.join();
  for (size_t r = 0; r < ranges; ++r) {  // every range before the first unclean one was scanned
    if (outcome[r] == kError) std::rethrow_exception(errors[r]);
    if (outcome[r] == kCrowded) return false;
  }
  return true;
}

// Every tracked person's detections, frame by frame (frames it was not seen in
// between its first and last are all-zero: gaps for its take).
std::vector<Person> track_people(const FitArgs& a, const mvfit_rig* rig, mvfit_keypoint_sequence* seq,
                                 const Capture& base, double fps) {
  const size_t V = base.cameras.size(), K = static_cast<size_t>(base.num_keypoints);
  long lo, hi;
  parse_range(a.in.frames, lo, hi);
  size_t F = 0;
  check(mvfit_keypoint_sequence_num_frames(&F, seq), kInternal, "keypoints");
  mvfit_triangulate_options tri = MVFIT_TRIANGULATE_OPTIONS_INIT;
  tri.min_confidence = a.in.min_confidence;
  tri.robust = a.in.robust ? 1 : 0;
  mvfit_tracker_options to = MVFIT_TRACKER_OPTIONS_INIT;
  to.fit = 0;  // association and tracking; each person is fitted by the pipeline below
  to.num_keypoints = static_cast<uint32_t>(K);
  to.fps = fps;
  to.max_people = static_cast<uint32_t>(a.in.max_people);
  to.triangulation = &tri;
  mvfit_tracker* tp = nullptr;
  check(mvfit_tracker_new(&tp, rig, nullptr, &to), kUsage, "person tracking");
  std::unique_ptr<mvfit_tracker, TrackerFree> tracker(tp);
  std::vector<size_t> index;  // tracker frame -> sequence frame
  std::vector<long> numbers;
  for (size_t f = 0; f < F; ++f) {
    check_interrupted();
    int64_t number = 0;
    check(mvfit_keypoint_sequence_frame_number(&number, seq, f), kInternal, "keypoints");
    if (number < lo || (hi >= 0 && number >= hi)) continue;
    std::vector<double> kp, one(K * 3);
    std::vector<size_t> counts(V);
    for (size_t v = 0; v < V; ++v) {
      uint32_t n = 0;
      check(mvfit_keypoint_sequence_num_people(&n, seq, f, v), kInternal, "keypoints");
      counts[v] = n;
      for (uint32_t p = 0; p < n; ++p) {
        check(mvfit_keypoint_sequence_person(one.data(), one.size(), seq, f, v, p), kInternal, "keypoints");
        kp.insert(kp.end(), one.begin(), one.end());
      }
    }
    check(mvfit_tracker_add_frame(nullptr, tp, kp.data(), counts.data(), V, K), kInternal, "person tracking");
    index.push_back(f);
    numbers.push_back(static_cast<long>(number));
  }
  if (index.empty())
    die(kInput, "--keypoints " + a.in.keypoints + ": no frames" + (a.in.frames.empty() ? "" : " in --frames " + a.in.frames));
  size_t n = 0;
  check(mvfit_tracker_ids(nullptr, 0, &n, tp), kInternal, "person tracking");
  std::vector<int32_t> ids(n);
  check(mvfit_tracker_ids(ids.data(), n, &n, tp), kInternal, "person tracking");
  std::vector<Person> people;
  for (int32_t id : ids) {
    if (a.in.person != "all" && std::to_string(id) != a.in.person) continue;
    mvfit_track_info info;
    info.version = MVFIT_TRACK_INFO_VERSION;
    check(mvfit_tracker_track(&info, tp, id), kInternal, "person tracking");
    Person p;
    p.id = id;
    p.observed = info.frames_observed;
    p.cap = base;
    std::vector<int32_t> det(V);
    for (size_t t = info.first_frame; t <= info.last_seen; ++t) {
      check(mvfit_tracker_track_detections(det.data(), V, &n, tp, id, t), kInternal, "person tracking");
      std::vector<double> kp(V * K * 3, 0.0);
      for (size_t v = 0; v < V; ++v)
        if (det[v] >= 0)
          check(mvfit_keypoint_sequence_person(&kp[v * K * 3], K * 3, seq, index[t], v, static_cast<uint32_t>(det[v])),
                kInternal, "keypoints");
      p.cap.frame_numbers.push_back(numbers[t]);
      p.cap.kp2d.push_back(std::move(kp));
    }
    people.push_back(std::move(p));
  }
  if (people.empty()) {
    if (a.in.person != "all") {
      std::string known;
      for (int32_t id : ids) known += (known.empty() ? "" : ", ") + std::to_string(id);
      die(kInput, "--person " + a.in.person + ": no such person (ids: " + (known.empty() ? "none" : known) + ")");
    }
    return people;  // nobody tracked long enough: run_fit_people falls back to the single-person path
  }
  // The main person first: the one seen in the most frames.
  std::stable_sort(people.begin(), people.end(), [](const Person& x, const Person& y) { return x.observed > y.observed; });
  for (size_t i = 1; i < people.size(); ++i) people[i].folder = "people/" + std::to_string(people[i].id);
  return people;
}

// keypoints3d/ and smpl/ with every person of each frame (EasyMocap's
// multi-person form; a frame nobody was triangulated in gets an empty list);
// each person's own files under people/<id>/ get its id too.
void merge_easymocap(const std::vector<Person>& people, OutputDir& out) {
  std::map<long, json> k3, sm;
  for (const Person& p : people) {
    const std::string dir = p.folder.empty() ? "" : p.folder + "/";
    for (const FrameResult& r : p.results) {
      const std::string name = frame_name(r.frame) + ".json";
      auto add = [&](std::map<long, json>& m, const std::string& what, bool listed) {
        const std::string path = out.file(dir + what + "/" + name);
        json own = load_json(path);
        own[0]["id"] = p.id;
        if (!p.folder.empty()) save_json(path, own);
        if (!m.count(r.frame)) m[r.frame] = json::array();
        if (listed) m[r.frame].push_back(own[0]);
      };
      add(k3, "keypoints3d", r.triangulated > 0);  // every frame has one (all zero when not triangulated)
      if (r.fitted) add(sm, "smpl", true);
    }
  }
  for (auto* m : {&k3, &sm})
    for (auto& [frame, list] : *m) {
      std::sort(list.begin(), list.end(), [](const json& x, const json& y) { return x["id"] < y["id"]; });
      save_json(out.file(std::string(m == &k3 ? "keypoints3d/" : "smpl/") + frame_name(frame) + ".json"), list);
    }
}

void draw_overlays(const std::vector<Person>& people, const FitArgs& a, const mvfit_rig* rig,
                   const mvfit_model* model, const mvfit_layout* layout, OutputDir& out) {
  Overlays ov(rig, people[0].cap, a.in.images, a.out.wireframe);
  BodyEval body(model, layout);
  std::map<long, std::vector<std::pair<const Person*, size_t>>> fitted;  // frame -> (person, index)
  for (const Person& p : people)
    for (size_t i = 0; i < p.results.size(); ++i)
      if (p.results[i].fitted) fitted[p.results[i].frame].emplace_back(&p, i);
  size_t n = 0;
  for (auto& [frame, who] : fitted) {
    if (n++ % static_cast<size_t>(a.out.overlay_every) != 0) continue;
    std::sort(who.begin(), who.end(), [](const auto& x, const auto& y) { return x.first->id < y.first->id; });
    bool first = true;
    for (const auto& [p, i] : who) {
      const FrameResult& r = p->results[i];
      std::vector<double> verts;
      body.evaluate(r.params, &verts, nullptr, nullptr);
      ov.write(out, r, verts, body, p->cap.kp2d[i], kPalette[static_cast<size_t>(p->id) % 8], !first);
      first = false;
    }
  }
}

// The single-person path (--person auto) as person 0: the same files, plus
// main_person and people in summary.json.
int fit_one(const FitArgs& a, const mvfit_rig* rig, const mvfit_layout* layout, const mvfit_model* model,
            const Capture& cap, const RunOptions& ro, OutputDir& out, const char* why) {
  InputArgs in = a.in;
  in.person = "auto";
  Summary s = run_pipeline(cap, rig, layout, model, in, a.out, ro, out, nullptr);
  json sum = load_json(out.file("summary.json"));
  sum["main_person"] = 0;
  sum["people"] = json::array({json{{"id", 0}, {"folder", "."}, {"frames", s.frames}, {"fitted", s.fitted},
                                    {"median_reproj_error_px", std::round(s.median_reproj_px * 1e3) / 1e3}}});
  save_json(out.file("summary.json"), sum, 2);
  out.commit();
  std::printf("cameras matched to keypoint folders by %s\n", cap.matched_by.c_str());
  std::printf("people: 1 (%s)\n", why);
  print_summary(s, true, out.final_path());
  return kOk;
}

}  // namespace

int run_fit_people(const FitArgs& a) {
  check_take_outputs(a.out);
  LayoutPtr layout = load_layout(a.in.layout);
  OutputDir out(a.out.out, a.out.force);
  RigPtr rig = load_rig(a.in.calib);
  ModelPtr model = load_model(a.in.model);
  OffsetsPtr offsets;
  if (!a.in.offsets.empty()) offsets = load_offsets(a.in.offsets, model.get(), layout.get());
  MarkersPtr markers = load_markers(a.out.markers, model.get(), layout.get());
  const Capture streamed = open_capture(a.in, rig.get(), layout.get());
  RunOptions ro;
  ro.offsets = offsets.get();
  ro.offsets_path = a.in.offsets;
  ro.fps = a.out.fps > 0 ? a.out.fps : 30.0;
  ro.images = a.in.images.empty() ? nullptr : a.in.images.c_str();
  ro.markers = markers.get();
  if (single_person(a.in, streamed, worker_count(a.out.threads))) {
    if (a.in.person != "all" && a.in.person != "0")
      die(kInput, "--person " + a.in.person + ": no such person (one person in this capture: id 0)");
    return fit_one(a, rig.get(), layout.get(), model.get(), streamed, ro, out, "one detection per view at most");
  }
  // Several people: association and tracking see the whole capture.
  Capture base = streamed;
  base.frame_numbers.clear();
  base.index.reset();
  size_t all = 0;
  check(mvfit_keypoint_index_num_frames(&all, streamed.index.get()), kInternal, "keypoints");
  mvfit_keypoint_sequence* sp = nullptr;
  check_read(mvfit_keypoint_index_read(&sp, streamed.index.get(), 0, all), a.in, base);
  SequencePtr seq(sp);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Person> people = track_people(a, rig.get(), seq.get(), base, ro.fps);
  if (people.empty())  // e.g. fewer frames than a track needs for its id (min_hits)
    return fit_one(a, rig.get(), layout.get(), model.get(), streamed, ro, out,
                   "nobody tracked long enough for an id; the person consistent across views");
  OutputArgs oa = a.out;
  oa.overlay_every = 0;  // drawn below, every person in one image
  for (Person& p : people) {
    if (p.folder.empty()) {
      p.summary = run_pipeline(p.cap, rig.get(), layout.get(), model.get(), a.in, oa, ro, out, &p.results);
      continue;
    }
    try {
      OutputDir sub(out.file(p.folder), false);
      p.summary = run_pipeline(p.cap, rig.get(), layout.get(), model.get(), a.in, oa, ro, sub, &p.results);
      sub.commit();
    } catch (const CliError& e) {  // someone else nobody could fit: reported, not fatal
      if (e.exit_code != kNoData) throw;
      std::fprintf(stderr, "mvfit: person %d: %s\n", p.id, e.what());
      p.results.clear();
      p.summary = Summary();
      p.summary.frames = static_cast<long>(p.cap.frame_numbers.size());
      p.summary.skipped = p.summary.frames;
      p.folder = "";
    }
  }
  people.erase(std::remove_if(people.begin() + 1, people.end(), [](const Person& p) { return p.folder.empty(); }),
               people.end());
  merge_easymocap(people, out);
  if (a.out.overlay_every > 0) draw_overlays(people, a, rig.get(), model.get(), layout.get(), out);
  json sum = load_json(out.file("summary.json"));
  sum["main_person"] = people[0].id;
  json list = json::array();
  for (const Person& p : people)
    list.push_back({{"id", p.id},
                    {"folder", p.folder.empty() ? "." : p.folder},
                    {"frames", p.summary.frames},
                    {"fitted", p.summary.fitted},
                    {"median_reproj_error_px", std::round(p.summary.median_reproj_px * 1e3) / 1e3}});
  sum["people"] = list;
  // The speed is the whole run's: tracking and every person's pipeline.
  Summary whole = people[0].summary;
  whole.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  whole.fps = whole.seconds > 0 ? whole.frames / whole.seconds : 0;
  sum["frames_per_second"] = std::round(whole.fps * 100) / 100;
  sum["seconds"] = std::round(whole.seconds * 1e3) / 1e3;
  save_json(out.file("summary.json"), sum, 2);
  out.commit();
  std::printf("cameras matched to keypoint folders by %s\n", base.matched_by.c_str());
  std::printf("people tracked: %zu (main person: id %d)\n", people.size(), people[0].id);
  for (const Person& p : people)
    std::printf("  person %d: %ld frames, %ld fitted, median reprojection error %.2f px%s\n", p.id, p.summary.frames,
                p.summary.fitted, p.summary.median_reproj_px, p.folder.empty() ? "" : (" (" + p.folder + ")").c_str());
  print_summary(whole, true, out.final_path());
  return kOk;
}

}  // namespace mvcli
