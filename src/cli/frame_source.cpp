#include "frame_source.hpp"

#include <cmath>

namespace mvcli {

namespace {

struct SelectorFree { void operator()(mvfit_person_selector* s) const { mvfit_person_selector_free(s); } };
struct IndexFree { void operator()(mvfit_keypoint_index* i) const { mvfit_keypoint_index_free(i); } };

}  // namespace

struct FrameReader::Impl {
  const Capture& cap;
  const InputArgs& in;
  size_t V, K;
  bool choose;    // --person auto / all: the consistent person; else the N-th of every file
  uint32_t nth = 0;
  std::unique_ptr<mvfit_person_selector, SelectorFree> selector;
  SequencePtr seq;
  size_t first = 0;
  std::vector<FrameInput> frames;
  std::vector<char> crowded, found;  // per loaded frame
  std::vector<std::vector<double>> track;  // per loaded frame: what tracking goes on from

  Impl(const Capture& c, const mvfit_rig* rig, const InputArgs& i)
      : cap(c), in(i), V(c.cameras.size()), K(static_cast<size_t>(c.num_keypoints)) {
    choose = in.person == "auto" || in.person == "all";
    if (!choose) nth = static_cast<uint32_t>(std::stoul(in.person));
    if (!cap.index || !choose) return;
    mvfit_select_options so = MVFIT_SELECT_OPTIONS_INIT;
    // The pool's triangulation, so that the selector's can stand for it.
    so.triangulation.min_confidence = in.min_confidence;
    so.triangulation.robust = in.robust ? 1 : 0;
    mvfit_person_selector* s = nullptr;
    check(mvfit_person_selector_new(&s, rig, K, &so), kUsage, "person selection options");
    selector.reset(s);
  }

  void select_one(size_t i, const Track* prev) {
    FrameInput& f = frames[i];
    f.points3d.assign(3 * K, kNaN);
    f.tri.resize(K);
    track[i].assign(3 * K, kNaN);
    double err = kNaN;
    check(mvfit_person_selector_select(f.kp2d.data(), f.kp2d.size(), nullptr, &err, f.points3d.data(), f.tri.data(),
                                       track[i].data(), K, selector.get(), seq.get(), i,
                                       prev && prev->found ? prev->points.data() : nullptr),
          kInternal, "person selection");
    f.triangulated = true;
    found[i] = std::isfinite(err);
  }
};

FrameReader::FrameReader(const Capture& cap, const mvfit_rig* rig, const InputArgs& in)
    : impl_(std::make_unique<Impl>(cap, rig, in)) {}
FrameReader::~FrameReader() = default;

void FrameReader::load(size_t first, size_t count) {
  Impl& m = *impl_;
  m.first = first;
  m.frames.assign(count, FrameInput{});
  m.crowded.assign(count, 0);
  m.found.assign(count, 0);
  m.track.assign(count, {});
  if (!m.cap.index && m.cap.source) {  // served (one tracked person)
    std::vector<std::vector<double>> kp = m.cap.source(first, count);
    for (size_t i = 0; i < count; ++i) m.frames[i].kp2d = std::move(kp[i]);
    return;
  }
  if (!m.cap.index) {  // read whole
    for (size_t i = 0; i < count; ++i) m.frames[i].kp2d = m.cap.kp2d[first + i];
    return;
  }
  mvfit_keypoint_sequence* s = nullptr;
  check_read(mvfit_keypoint_index_read(&s, m.cap.index.get(), m.cap.index_first + first, count), m.in, m.cap);
  m.seq.reset(s);
  for (size_t i = 0; i < count; ++i) {
    m.frames[i].kp2d.assign(m.V * m.K * 3, 0.0);
    std::vector<int32_t> choice(m.V, -1);
    for (size_t v = 0; v < m.V; ++v) {
      uint32_t people = 0;
      check(mvfit_keypoint_sequence_num_people(&people, s, i, v), kInternal, "keypoints");
      m.crowded[i] |= people > 1;
      if (m.crowded[i] && m.cap.single_only) throw CrowdedCapture();
      choice[v] = m.nth < people ? static_cast<int32_t>(m.nth) : -1;
    }
    if (!m.choose)
      check(mvfit_keypoint_sequence_frame(m.frames[i].kp2d.data(), m.frames[i].kp2d.size(), s, i, choice.data()),
            kInternal, "keypoints frame");
    else if (!m.crowded[i])
      m.select_one(i, nullptr);
  }
}

Track FrameReader::select(const std::function<Track()>& start) {
  Impl& m = *impl_;
  Track t;
  bool known = false;  // t is the state before the current frame
  if (m.selector)
    for (size_t i = 0; i < m.frames.size(); ++i) {
      if (m.crowded[i]) {
        if (!known) t = start(), known = true;
        m.select_one(i, &t);
      }
      if (m.found[i]) {
        t.found = known = true;
        t.points = std::move(m.track[i]);
      }
    }
  m.seq.reset();
  return known || !m.selector ? t : start();
}

FrameInput FrameReader::take(size_t i) { return std::move(impl_->frames[i]); }

Capture open_capture(const InputArgs& in, const mvfit_rig* rig, const mvfit_layout* layout) {
  Capture cap;
  match_keypoint_folders(in, rig, layout, cap);
  std::vector<const char*> cdirs;
  for (const auto& d : cap.folders) cdirs.push_back(d.c_str());
  mvfit_keypoint_read_options ro = MVFIT_KEYPOINT_READ_OPTIONS_INIT;
  ro.layout = layout;
  mvfit_keypoint_index* ip = nullptr;
  check_read(mvfit_keypoint_index_open(&ip, cdirs.data(), cdirs.size(), &ro), in, cap);
  cap.index.reset(ip, IndexFree());
  long lo, hi;
  parse_range(in.frames, lo, hi);
  size_t F = 0;
  check(mvfit_keypoint_index_num_frames(&F, ip), kInternal, "keypoints");
  for (size_t f = 0; f < F; ++f) {  // frame numbers ascend: --frames is one run of them
    int64_t number = 0;
    check(mvfit_keypoint_index_frame_number(&number, ip, f), kInternal, "keypoints");
    if (number < lo || (hi >= 0 && number >= hi)) continue;
    if (cap.frame_numbers.empty()) cap.index_first = f;
    cap.frame_numbers.push_back(static_cast<long>(number));
  }
  if (cap.frame_numbers.empty())
    die(kInput, "--keypoints " + in.keypoints + ": no frames" + (in.frames.empty() ? "" : " in --frames " + in.frames));
  return cap;
}

}  // namespace mvcli
