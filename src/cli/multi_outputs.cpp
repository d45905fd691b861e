#include "multi_outputs.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

#include "overlays.hpp"
#include "writers.hpp"

namespace mvcli {
namespace {

using json = nlohmann::ordered_json;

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

void save_json(const std::string& path, const json& j) {
  std::ofstream f(path);
  f << j.dump() << "\n";
  f.close();
  if (!f) die(kOutput, path + ": cannot write");
}

// Person p's frame at take frame t (its index), or -1.
long at(const Person& p, size_t t) {
  return t >= p.first && t - p.first < p.flags.size() ? static_cast<long>(t - p.first) : -1;
}

struct FileClose { void operator()(std::FILE* f) const { std::fclose(f); } };

// A spooled body: betas, pose, trans, model keypoints.
void put(std::FILE* f, const std::vector<double>& v) {
  if (std::fwrite(v.data(), sizeof(double), v.size(), f) != v.size()) die(kOutput, "overlays: cannot spool a body");
}
void get(std::FILE* f, std::vector<double>& v) {
  if (std::fread(v.data(), sizeof(double), v.size(), f) != v.size()) die(kInternal, "overlays: cannot read a body back");
}

}  // namespace

void keep_body(Person& p, const FrameResult& r) {
  if (!r.fitted) return;
  if (!p.bodies) {
    std::FILE* f = std::tmpfile();  // unlinked: nothing is left behind
    if (!f) die(kOutput, "overlays: cannot create a temporary file");
    p.bodies.reset(f, FileClose());
    p.body_sizes[0] = r.params.betas.size(), p.body_sizes[1] = r.params.pose.size();
    p.body_sizes[2] = r.params.trans.size(), p.body_sizes[3] = r.model_kp.size();
  }
  int i = 0;
  for (const auto* v : {&r.params.betas, &r.params.pose, &r.params.trans, &r.model_kp}) {
    if (v->size() != p.body_sizes[i++]) die(kInternal, "overlays: bodies of different sizes");
    put(p.bodies.get(), *v);
  }
}

void merge_easymocap(const std::vector<Person>& people, const std::vector<long>& take_frames, OutputDir& out) {
  for (size_t t = 0; t < take_frames.size(); ++t) {
    const std::string name = frame_name(take_frames[t]) + ".json";
    json k3 = json::array(), sm = json::array();
    bool any = false, fitted = false;  // a result of anyone in this frame; a fit
    for (const Person& p : people) {
      const long i = at(p, t);
      if (i < 0) continue;
      const std::string dir = p.folder.empty() ? "" : p.folder + "/";
      auto add = [&](json& list, const std::string& what, bool listed) {
        const std::string path = out.file(dir + what + "/" + name);
        json own = load_json(path);
        own[0]["id"] = p.id;
        if (!p.folder.empty()) save_json(path, own);
        if (listed) list.push_back(own[0]);
      };
      any = true;
      add(k3, "keypoints3d", p.flags[i] & kTriangulated);  // every frame has one (all zero when not triangulated)
      if (p.flags[i] & kFitted) add(sm, "smpl", true), fitted = true;
    }
    auto by_id = [](const json& x, const json& y) { return x["id"] < y["id"]; };
    std::sort(k3.begin(), k3.end(), by_id);
    std::sort(sm.begin(), sm.end(), by_id);
    if (any) save_json(out.file("keypoints3d/" + name), k3);
    if (fitted) save_json(out.file("smpl/" + name), sm);
  }
}

void draw_overlays(const std::vector<Person>& people, const FitArgs& a, const mvfit_rig* rig,
                   const mvfit_model* model, const mvfit_layout* layout, const Capture& streamed, OutputDir& out) {
  Overlays ov(rig, people[0].cap, a.in.images, a.out.wireframe);
  BodyEval body(model, layout);
  constexpr size_t kRange = 64;  // frames read at a time
  const size_t T = streamed.frame_numbers.size(), every = static_cast<size_t>(a.out.overlay_every);
  size_t n = 0;  // frames anyone was fitted in, so far
  std::vector<size_t> read(people.size(), 0);  // per person: fitted frames passed (its spool's records)
  for (const Person& p : people)
    if (p.bodies && std::fseek(p.bodies.get(), 0, SEEK_SET) != 0) die(kInternal, "overlays: cannot read a body back");
  for (size_t t0 = 0; t0 < T; t0 += kRange) {
    const size_t count = std::min(kRange, T - t0);
    SequencePtr seq;  // read when a frame of the range is drawn
    for (size_t t = t0; t < t0 + count; ++t) {
      std::vector<std::pair<const Person*, size_t>> who;  // and its record
      for (size_t q = 0; q < people.size(); ++q)
        if (const long i = at(people[q], t); i >= 0 && (people[q].flags[i] & kFitted)) who.emplace_back(&people[q], read[q]++);
      if (who.empty() || n++ % every != 0) continue;
      if (!seq) {
        mvfit_keypoint_sequence* s = nullptr;
        check_read(mvfit_keypoint_index_read(&s, streamed.index.get(), streamed.index_first + t0, count), a.in, streamed);
        seq.reset(s);
      }
      std::sort(who.begin(), who.end(), [](const auto& x, const auto& y) { return x.first->id < y.first->id; });
      bool first = true;
      for (const auto& [p, k] : who) {
        FrameResult r;
        r.frame = streamed.frame_numbers[t];
        r.fitted = true;
        const size_t* n = p->body_sizes;
        r.params.betas.resize(n[0]);
        r.params.pose.resize(n[1]);
        r.params.trans.resize(n[2]);
        r.model_kp.resize(n[3]);
        const size_t record = n[0] + n[1] + n[2] + n[3];
        std::FILE* f = p->bodies.get();
        if (std::fseek(f, static_cast<long>(k * record * sizeof(double)), SEEK_SET) != 0)
          die(kInternal, "overlays: cannot read a body back");
        for (auto* v : {&r.params.betas, &r.params.pose, &r.params.trans, &r.model_kp}) get(f, *v);
        std::vector<double> verts;
        body.evaluate(r.params, &verts, nullptr, nullptr);
        ov.write(out, r, verts, body, person_frame(*p, seq.get(), t - t0, t - p->first),
                 kPalette[static_cast<size_t>(p->id) % 8], !first);
        first = false;
      }
    }
  }
}

}  // namespace mvcli
