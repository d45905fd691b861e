// mvfit fit with every person (the default; --person ID keeps one,
// --max-people N caps them): all detections go through mvfit_tracker
// (mvfit/multi.h: association across views and tracking with ids), then each
// tracked person runs the single-person pipeline on its own detections (own
// fitter, shape held, own take refinement). Outputs (docs/formats.md):
//  - the main person (seen in the most frames) as `mvfit fit --person auto`
//    writes it, at the top level (frames/, summary.json), but take.glb;
//  - every other person the same under people/<id>/;
//  - take.glb: one scene with every fitted person's body (people_glb.hpp);
//  - keypoints3d/ and smpl/: EasyMocap's multi-person files, one entry per
//    person seen (fitted) in that frame, with its `id`;
//  - overlays/: every fitted person drawn, coloured by id.
// Memory is bounded as on the single-person path: tracking reads and releases
// a range of frames at a time, each person's pipeline reads its frames from
// the files as it goes (multi_track.hpp), the files covering everyone are made
// frame by frame from what the pipelines wrote (multi_outputs.hpp).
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
#include "multi_outputs.hpp"
#include "multi_track.hpp"
#include "offsets.hpp"
#include "people_glb.hpp"
#include "pipeline.hpp"
#include "take_outputs.hpp"
#include "writers.hpp"

namespace mvcli {
namespace {

using json = nlohmann::ordered_json;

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

// For --person ID (not 0; all and 0 find out while fitting: run_fit_people):
// true when no view of any frame in --frames holds more than one detection:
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
  Capture streamed = open_capture(a.in, rig.get(), layout.get());
  RunOptions ro;
  ro.offsets = offsets.get();
  ro.offsets_path = a.in.offsets;
  ro.fps = a.out.fps > 0 ? a.out.fps : 30.0;
  ro.images = a.in.images.empty() ? nullptr : a.in.images.c_str();
  ro.markers = markers.get();
  if (a.in.person == "all" || a.in.person == "0") {
    // Fitted as one person while it is read (no pass before to count the
    // people: 9 % of a one-person run's CPU); the first view with several
    // people stops that run, and the capture starts over with tracking.
    streamed.single_only = true;
    try {
      return fit_one(a, rig.get(), layout.get(), model.get(), streamed, ro, out, "one detection per view at most");
    } catch (const CrowdedCapture&) {
      out.clear();
    }
    streamed.single_only = false;
  } else if (single_person(a.in, streamed, worker_count(a.out.threads))) {
    die(kInput, "--person " + a.in.person + ": no such person (one person in this capture: id 0)");
  }
  // Several people: association and tracking, a range of frames at a time.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Person> people = track_people(a, rig.get(), streamed, ro.fps);
  if (people.empty())  // e.g. fewer frames than a track needs for its id (min_hits)
    return fit_one(a, rig.get(), layout.get(), model.get(), streamed, ro, out,
                   "nobody tracked long enough for an id; the person consistent across views");
  OutputArgs oa = a.out;
  oa.overlay_every = 0;  // drawn below, every person in one image
  oa.no_glb = true;      // take.glb: the scene of everyone, fed as each person's frames are final
  std::unique_ptr<PeopleGlb> scene;
  if (parse_exports(a.out).glb)
    scene = std::make_unique<PeopleGlb>(out.file("take.glb"), model.get(), a.out.up, ro.fps, streamed.frame_numbers[0]);
  for (Person& p : people) {
    serve(p, streamed, a.in);
    RunOptions pro = ro;
    pro.observe = [&p, &scene, &a](const FrameResult& r) {
      p.flags.push_back(static_cast<uint8_t>((r.triangulated > 0 ? kTriangulated : 0) | (r.fitted ? kFitted : 0)));
      if (scene) scene->add(p.id, r);
      if (a.out.overlay_every > 0) keep_body(p, r);
    };
    if (p.folder.empty()) {
      p.summary = run_pipeline(p.cap, rig.get(), layout.get(), model.get(), a.in, oa, pro, out, nullptr);
      continue;
    }
    try {
      OutputDir sub(out.file(p.folder), false);
      p.summary = run_pipeline(p.cap, rig.get(), layout.get(), model.get(), a.in, oa, pro, sub, nullptr);
      sub.commit();
    } catch (const CliError& e) {  // someone else nobody could fit: reported, not fatal
      if (e.exit_code != kNoData) throw;
      std::fprintf(stderr, "mvfit: person %d: %s\n", p.id, e.what());
      p.flags.clear();
      p.summary = Summary();
      p.summary.frames = static_cast<long>(p.cap.frame_numbers.size());
      p.summary.skipped = p.summary.frames;
      p.folder = "";
    }
  }
  people.erase(std::remove_if(people.begin() + 1, people.end(), [](const Person& p) { return p.folder.empty(); }),
               people.end());
  merge_easymocap(people, streamed.frame_numbers, out);
  if (scene) scene->finish();
  if (a.out.overlay_every > 0) draw_overlays(people, a, rig.get(), model.get(), layout.get(), streamed, out);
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
  std::printf("cameras matched to keypoint folders by %s\n", streamed.matched_by.c_str());
  std::printf("people tracked: %zu (main person: id %d)\n", people.size(), people[0].id);
  for (const Person& p : people)
    std::printf("  person %d: %ld frames, %ld fitted, median reprojection error %.2f px%s\n", p.id, p.summary.frames,
                p.summary.fitted, p.summary.median_reproj_px, p.folder.empty() ? "" : (" (" + p.folder + ")").c_str());
  print_summary(whole, true, out.final_path());
  return kOk;
}

}  // namespace mvcli
