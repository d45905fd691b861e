#include "take_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "names.hpp"

namespace mvcli {

Exports parse_exports(const OutputArgs& oa) {
  Exports e;
  e.glb = false;
  std::string list = oa.exports;
  for (char& c : list) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    const std::string item = list.substr(start, end - start);
    start = end + 1;
    if (item.empty() || item == "none") continue;
    if (item == "glb") e.glb = true;
    else if (item == "bvh") e.bvh = true;
    else if (item == "trc") e.trc = true;
    else if (item == "csv") e.csv = true;
    else
      die(kUsage, "--export " + oa.exports + ": unknown export '" + item + "'" +
                      did_you_mean(item, {"glb", "bvh", "trc", "csv"}) + "; the exports are glb, bvh, trc, csv");
  }
  e.bvh = e.bvh || oa.bvh;
  e.trc = e.trc || oa.trc;
  e.csv = e.csv || oa.csv;
  if (oa.no_glb) e.glb = false;
  return e;
}

void check_take_outputs(const OutputArgs& o) {
  parse_exports(o);
  if (o.bvh_units != "cm" && o.bvh_units != "m") die(kUsage, "--bvh-units " + o.bvh_units + ": cm or m");
  if (o.trc_units != "m" && o.trc_units != "mm") die(kUsage, "--trc-units " + o.trc_units + ": m or mm");
}

MarkersPtr load_markers(const std::string& path, const mvfit_model* model, const mvfit_layout* layout) {
  if (path.empty()) return nullptr;
  require_file(path, "--markers");
  mvfit_marker_set* m = nullptr;
  check(mvfit_marker_set_load(&m, path.c_str(), model), kInput, "--markers " + path);
  MarkersPtr set(m);
  size_t n = 0;
  check(mvfit_marker_set_count(&n, m), kInternal, "markers");
  for (size_t i = 0; i < n; ++i) {
    const char* name = "";
    check(mvfit_marker_set_name(&name, m, i), kInternal, "markers");
    uint32_t k = 0;
    if (mvfit_layout_find_keypoint(&k, layout, name) == 0)
      die(kInput, "--markers " + path + ": marker '" + name + "' has the name of a " + mvfit_layout_name(layout) +
                      " keypoint (take.trc holds both): rename it");
  }
  return set;
}

namespace {

struct BvhFree { void operator()(mvfit_bvh_writer* w) const { mvfit_bvh_writer_free(w); } };
struct GlbFree { void operator()(mvfit_glb_writer* w) const { mvfit_glb_writer_free(w); } };
struct PointsFree { void operator()(mvfit_points_writer* w) const { mvfit_points_writer_free(w); } };
using PointsPtr = std::unique_ptr<mvfit_points_writer, PointsFree>;

// What the take files need of a frame.
struct TakeFrame {
  long frame = 0;
  bool fitted = false;
  std::vector<double> pose, trans, betas, expression, kp, markers, joints, tri;
};

// Frames used to tell the world's up axis when --up auto.
constexpr size_t kUpFrames = 10;

}  // namespace

struct TakeOutputs::Impl {
  const Capture& cap;
  const mvfit_layout* layout;
  const mvfit_model* model;
  const OutputArgs& oa;
  const RunOptions& ro;
  const OutputDir& out;
  Exports ex;
  std::vector<std::string> kp_names, marker_names;

  // Settled on the first fitted frames: up axis and shape.
  char up_axis = 0;  // 0 while undecided
  std::vector<double> shape;
  bool shape_final = false;
  double up_y = 0, up_z = 0;
  size_t up_seen = 0;
  std::deque<TakeFrame> held;  // until both are settled

  // take.glb: every frame number from the first fitted to the last, streamed
  // (the library spools them); a skipped frame holds the pose before it.
  std::unique_ptr<mvfit_glb_writer, GlbFree> glb;
  std::vector<double> glb_hold_pose, glb_hold_trans, glb_hold_expr;  // the last fitted frame's
  size_t glb_expressions = 0;  // expression values per frame (the fit's; morph targets)
  long glb_last = 0;                                  // and its frame number
  std::vector<double> last_betas;
  size_t fitted = 0;  // fitted frames written

  std::unique_ptr<mvfit_bvh_writer, BvhFree> bvh;
  std::vector<double> bvh_hold_pose, bvh_hold_trans;  // the last written pose
  size_t bvh_gap = 0;                                 // skipped frames since
  PointsPtr trc, csv_tri, csv_kp, csv_joints, csv_markers;

  Impl(const Capture& c, const mvfit_layout* l, const mvfit_model* m, const OutputArgs& o, const RunOptions& r,
       const OutputDir& d)
      : cap(c), layout(l), model(m), oa(o), ro(r), out(d), ex(parse_exports(o)) {
    for (int k = 0; k < c.num_keypoints; ++k) {
      const char* n = "";
      check(mvfit_layout_keypoint_name(&n, l, static_cast<uint32_t>(k)), kInternal, "layout");
      kp_names.emplace_back(n);
    }
    if (r.markers) {
      size_t n = 0;
      check(mvfit_marker_set_count(&n, r.markers), kInternal, "markers");
      for (size_t i = 0; i < n; ++i) {
        const char* s = "";
        check(mvfit_marker_set_name(&s, r.markers, i), kInternal, "markers");
        marker_names.emplace_back(s);
      }
    }
    if (!ro.fit) ex = Exports{false, false, false, ex.csv};
    if (oa.up == "y" || oa.up == "z") up_axis = oa.up[0];
    if (ex.csv) {
      // Triangulated points of every frame: the one CSV that does not wait.
      csv_tri = points(out.file("csv/triangulated.csv"), MVFIT_POINTS_CSV, kp_names, false);
    }
  }

  PointsPtr points(const std::string& path, int format, const std::vector<std::string>& names, bool z_up) {
    std::vector<const char*> cn;
    for (const auto& n : names) cn.push_back(n.c_str());
    mvfit_points_options o = MVFIT_POINTS_OPTIONS_INIT;
    o.fps = ro.fps;
    o.z_up = z_up ? 1 : 0;
    o.millimetres = format == MVFIT_POINTS_TRC && oa.trc_units == "mm" ? 1 : 0;
    mvfit_points_writer* w = nullptr;
    check(mvfit_points_writer_new(&w, path.c_str(), format, cn.data(), cn.size(), &o), kOutput, path);
    return PointsPtr(w);
  }

  void add_points(mvfit_points_writer* w, long frame, const std::vector<double>& pts, const std::string& what) {
    const int64_t f = frame;
    check(mvfit_points_writer_add(w, &f, pts.data(), 1), kOutput, what);
  }

  bool opened = false;

  // Both settled: open the writers that need them.
  void open() {
    opened = true;
    const bool z_up = up_axis == 'z';
    if (ex.glb) {
      mvfit_glb_options o = MVFIT_GLB_OPTIONS_INIT;
      o.fps = ro.fps;
      o.z_up = z_up ? 1 : 0;
      // SMPL-X: the fitted expression as morph targets, so the face plays back.
      for (const auto& t : held)
        if (t.fitted) {
          glb_expressions = t.expression.size();
          break;
        }
      o.num_expression = glb_expressions;
      const std::string p = out.file("take.glb");
      mvfit_glb_writer* w = nullptr;
      check(mvfit_glb_writer_new(&w, p.c_str(), model, &o), kOutput, p);
      glb.reset(w);
    }
    if (ex.bvh) {
      mvfit_bvh_options o = MVFIT_BVH_OPTIONS_INIT;
      o.fps = ro.fps;
      o.z_up = z_up ? 1 : 0;
      o.scale = oa.bvh_units == "m" ? 1.0 : 100.0;
      const std::string p = out.file("take.bvh");
      mvfit_bvh_writer* w = nullptr;
      check(mvfit_bvh_writer_new(&w, p.c_str(), model, shape.data(), shape.size(), &o), kOutput, p);
      bvh.reset(w);
    }
    if (ex.trc) {
      std::vector<std::string> names = kp_names;
      names.insert(names.end(), marker_names.begin(), marker_names.end());
      trc = points(out.file("take.trc"), MVFIT_POINTS_TRC, names, z_up);
    }
    if (ex.csv && ro.fit) {
      csv_kp = points(out.file("csv/keypoints.csv"), MVFIT_POINTS_CSV, kp_names, false);
      std::vector<std::string> joints;
      for (int j = 0; j < mvfit_model_num_joints(model); ++j) {
        const char* n = "";
        check(mvfit_model_joint_name(model, j, &n), kInternal, "model");
        joints.emplace_back(n);
      }
      csv_joints = points(out.file("csv/joints.csv"), MVFIT_POINTS_CSV, joints, false);
      if (!marker_names.empty()) csv_markers = points(out.file("csv/markers.csv"), MVFIT_POINTS_CSV, marker_names, false);
    }
  }

  void write(const TakeFrame& t) {
    if (glb && t.fitted) {
      // Frames since the last fitted one hold its pose, so the animation keeps
      // the capture's timing.
      std::vector<double> e = t.expression;
      e.resize(glb_expressions, 0.0);  // every fit of a run has the same count
      for (long fr = glb_last + 1; !glb_hold_trans.empty() && fr < t.frame; ++fr)
        check(mvfit_glb_writer_add_frames(glb.get(), glb_hold_pose.data(), glb_hold_trans.data(), glb_hold_expr.data(), 1),
              kOutput, "take.glb");
      check(mvfit_glb_writer_add_frames(glb.get(), t.pose.data(), t.trans.data(), e.data(), 1), kOutput, "take.glb");
      glb_hold_pose = t.pose;
      glb_hold_trans = t.trans;
      glb_hold_expr = std::move(e);
      glb_last = t.frame;
    }
    if (t.fitted) last_betas = t.betas, ++fitted;
    if (bvh && t.fitted) {
      // A skipped frame inside the take holds the last pose, so the timing
      // stays the capture's; leading and trailing skipped frames are left out.
      for (; bvh_gap > 0 && !bvh_hold_pose.empty(); --bvh_gap)
        check(mvfit_bvh_writer_add(bvh.get(), bvh_hold_pose.data(), bvh_hold_trans.data(), 1), kOutput, "take.bvh");
      check(mvfit_bvh_writer_add(bvh.get(), t.pose.data(), t.trans.data(), 1), kOutput, "take.bvh");
      bvh_hold_pose = t.pose;
      bvh_hold_trans = t.trans;
      bvh_gap = 0;
    } else if (bvh) {
      ++bvh_gap;
    }
    if (t.fitted && trc) {
      std::vector<double> p = t.kp;
      p.insert(p.end(), t.markers.begin(), t.markers.end());
      add_points(trc.get(), t.frame, p, "take.trc");
    }
    if (t.fitted && csv_kp) {
      add_points(csv_kp.get(), t.frame, t.kp, "csv/keypoints.csv");
      add_points(csv_joints.get(), t.frame, t.joints, "csv/joints.csv");
      if (csv_markers) add_points(csv_markers.get(), t.frame, t.markers, "csv/markers.csv");
    }
  }

  void settle_up(const std::vector<double>& pose) {
    // The world direction of the model's up axis: the second column of
    // R(global orientation).
    double R[9];
    check(mvfit_rotation_to_matrix(R, pose.data()), kInternal, "rotation");
    up_y += R[4];
    up_z += R[7];
    if (++up_seen >= kUpFrames) up_axis = std::abs(up_z) > std::abs(up_y) ? 'z' : 'y';
  }

  void flush() {
    while (!held.empty()) {
      write(held.front());
      held.pop_front();
    }
  }
};

TakeOutputs::TakeOutputs(const Capture& cap, const mvfit_layout* layout, const mvfit_model* model,
                         const OutputArgs& oa, const RunOptions& ro, const OutputDir& out)
    : impl_(std::make_unique<Impl>(cap, layout, model, oa, ro, out)) {}

TakeOutputs::~TakeOutputs() = default;

char TakeOutputs::up() const { return impl_->up_axis ? impl_->up_axis : 'y'; }

void TakeOutputs::add(const FrameResult& r) {
  Impl& m = *impl_;
  if (m.csv_tri) m.add_points(m.csv_tri.get(), r.frame, r.points3d, "csv/triangulated.csv");
  TakeFrame t;
  t.frame = r.frame;
  t.fitted = r.fitted;
  if (r.fitted) {
    t.pose = r.params.pose;
    t.trans = r.params.trans;
    t.betas = r.params.betas;
    t.expression = r.params.expression;
    t.kp = r.model_kp;
    t.markers = r.markers;
    t.joints = r.joints;
    if (!m.up_axis) m.settle_up(t.pose);
    if (!m.shape_final && r.shape_final) m.shape = r.params.betas, m.shape_final = true;
  }
  m.held.push_back(std::move(t));
  if (!m.up_axis || !m.shape_final) return;  // held back until both are settled
  if (!m.opened) m.open();
  m.flush();
}

void TakeOutputs::finish() {
  Impl& m = *impl_;
  if (!m.up_axis) m.up_axis = m.up_seen == 0 || std::abs(m.up_z) <= std::abs(m.up_y) ? 'y' : 'z';
  if (!m.shape_final) {  // never held: the last fitted frame's, as take.glb
    m.shape = m.last_betas;
    for (const auto& t : m.held)
      if (t.fitted) m.shape = t.betas;
    m.shape_final = !m.shape.empty();
  }
  if (!m.opened && m.shape_final) m.open();
  m.flush();
  if (m.csv_tri) check(mvfit_points_writer_finish(m.csv_tri.get()), kOutput, "csv/triangulated.csv");
  if (m.fitted == 0) return;  // nothing fitted: the caller reports it
  for (mvfit_points_writer* w : {m.trc.get(), m.csv_kp.get(), m.csv_joints.get(), m.csv_markers.get()})
    if (w) check(mvfit_points_writer_finish(w), kOutput, "take files");
  if (m.bvh) check(mvfit_bvh_writer_finish(m.bvh.get()), kOutput, "take.bvh");
  // The body's shape: the last fitted frame's (the take's, or after the
  // refinement equal to it to rounding).
  if (m.glb) check(mvfit_glb_writer_finish(m.glb.get(), m.last_betas.data(), m.last_betas.size()), kOutput, "take.glb");
}

}  // namespace mvcli
