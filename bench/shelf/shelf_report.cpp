#include "shelf_report.hpp"

#include "layout_variants.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "actor_joints.hpp"
#include "evaluate.hpp"
#include "keypoint_offsets.hpp"
#include "multi_report.hpp"
#include "report.hpp"
#include "take_sweep.hpp"

namespace shelf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Setup {
  const ShelfData* d;
  const mvfit_model* model;
  long learn;
  FrameFilter all, learning, held;
};

std::string mm(double v) { return fmt("%.1f", v); }
std::string pct(double v) { return fmt("%.1f", 100 * v); }

// Columns: actor 0 on all frames and on the held-out frames, then the others.
struct Col {
  std::string name;
  size_t actor;
  FrameFilter keep;
  bool held_out;  // actor 0's frames the offsets never saw
};

std::vector<Col> columns(const Setup& s) {
  std::vector<Col> c;
  const auto& a = s.d->actors;
  c.push_back({"actor " + a[0] + ", all", 0, s.all, false});
  c.push_back({"actor " + a[0] + ", frames " + std::to_string(s.learn) + "+", 0, s.held, true});
  for (size_t i = 1; i < a.size(); ++i) c.push_back({"actor " + a[i], i, s.all, true});
  return c;
}

std::vector<std::string> header(const std::string& first, const std::vector<Col>& cols, const char* last = nullptr) {
  std::vector<std::string> h{first};
  for (const auto& c : cols) h.push_back(c.name);
  if (last) h.emplace_back(last);
  return h;
}

PipelineOptions opts(const std::string& name, bool fit, bool robust, bool refine = true,
                     const mvfit_layout* layout = nullptr) {
  PipelineOptions o;
  o.name = name;
  o.fit = fit;
  o.robust = robust;
  o.refine = refine;
  o.layout = layout;
  return o;
}

double elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string shelf_report(const ShelfArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  Model model = open_model(a.model);
  mvfit_model* mp = model.get();
  const ShelfData d = load_shelf(a.dir, a.max_frames);
  std::fprintf(stderr, "bench_shelf: Shelf %zu frames, %zu actors loaded (%.1f s)\n", d.frames.size(), d.actors.size(),
               elapsed(t0));
  Setup s{&d, mp, a.learn_frames, [](size_t) { return true; },
          [&d, &a](size_t f) { return d.frames[f] < a.learn_frames; },
          [&d, &a](size_t f) { return d.frames[f] >= a.learn_frames; }};
  const mvfit_layout* layout = d.layout.get();
  const std::vector<Col> cols = columns(s);
  const size_t A = d.actors.size();
  std::ostringstream md;

  const Predictor mid = fit_predictor(mp, layout, "shelf", d.truth_joints);
  const Predictor pj = fit_predictor(mp, layout, "shelf_pelvis_joint", d.truth_joints);
  // ---- the keypoint offsets (docs/layouts.md): chosen on actor 0's learning frames only ----
  Table sweep({"keypoints", "offset: lateral, up, forward (cm)", "frame", "weight", "actor " + d.actors[0] + " frames < " +
                                                                       std::to_string(a.learn_frames) +
                                                                       ": 13-joint mean (mm)", "PCP (%)"});
  std::string take_sweep;
  if (a.sweep) {
    // One kind at a time, the others as built in. Hips: height first (the detectors'
    // hips sit above Shelf's annotated ones), then depth and width around the best
    // height, then the same point in the hip joint's own frame. Shoulders (the
    // collars' frames; BODY_25's neck, their midpoint, moves with them): height.
    struct Cand {
      const char* kind;
      std::vector<TermEdit> edits;
      const char* frame;
      double lat, up, fwd, weight = 0.0;  // weight 0: the built-in one
    };
    const std::vector<TermEdit> hips = {{1, 0, 1.0}, {2, 0, -1.0}}, hips_own = {{1, -1, 1.0}, {2, -1, -1.0}};
    const std::vector<TermEdit> shoulders = {{16, 13, 1.0}, {17, 14, -1.0}};
    std::vector<Cand> cands = {{"hips", hips_own, "hip", 0, 0, 0}};
    for (double up : {0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06}) cands.push_back({"hips", hips, "pelvis", 0.0, up, -0.01});
    for (double fwd : {-0.03, -0.02, 0.0, 0.01}) cands.push_back({"hips", hips, "pelvis", 0.0, 0.05, fwd});
    for (double lat : {-0.015, 0.015}) cands.push_back({"hips", hips, "pelvis", lat, 0.05, -0.01});
    cands.push_back({"hips", hips_own, "hip", 0.0, 0.05, -0.01});
    // The hips' weight (0.5 when the hip point was thought unreliable), then the
    // height again at the best weight.
    for (double w : {0.25, 0.5, 1.0, 1.5}) cands.push_back({"hips", hips, "pelvis", 0.0, 0.05, -0.01, w});
    for (double up : {0.04, 0.06}) cands.push_back({"hips", hips, "pelvis", 0.0, up, -0.01, 1.0});
    for (double up : {0.0, 0.015, 0.025, 0.035}) cands.push_back({"shoulders", shoulders, "collar", 0.0, up, -0.005});
    for (const Cand& c : cands) {
      const LayoutH l = with_term_offset(layout, c.edits, c.lat, c.up, c.fwd, c.weight);
      const ActorRun r = run_actor(d, mp, 0, opts("sweep", true, true, true, l.get()));
      const Predictor pm = fit_predictor(mp, l.get(), "shelf", d.truth_joints);
      const ActorScore sc = score(d, 0, r, pm, s.learning);
      sweep.row({c.kind, fmt("%g", 100 * c.lat) + ", " + fmt("%g", 100 * c.up) + ", " + fmt("%g", 100 * c.fwd),
                 c.frame, c.weight > 0 ? fmt("%g", c.weight) : "built in", mm(sc.mean13_mm()), pct(sc.pcp())});
    }
    std::fprintf(stderr, "bench_shelf: keypoint offset sweep done (%.1f s)\n", elapsed(t0));
    take_sweep = take_param_sweep(d, mp, s.learning, s.held);
    std::fprintf(stderr, "bench_shelf: take parameter sweep done (%.1f s)\n", elapsed(t0));
  }

  std::vector<PipelineOptions> variants = {
      opts("weighted triangulation (the detections' keypoints)", false, false),
      opts("robust triangulation", false, true),
      opts("fit, defaults (`mvfit fit`: robust, take refinement)", true, true),
      opts("fit, `--no-refine` (per-frame fits)", true, true, false),
      opts("fit, `--no-robust`", true, false),
      opts("fit, `--no-robust --no-refine` (the earlier default)", true, false, false),
      opts("fit, defaults + learned keypoint offsets (`--learn-offsets`)", true, true)};
  variants.back().learn_offsets = true;
  std::vector<std::vector<ActorRun>> runs(variants.size());
  for (size_t v = 0; v < variants.size(); ++v) {
    for (size_t i = 0; i < A; ++i) runs[v].push_back(run_actor(d, mp, i, variants[v]));
    std::fprintf(stderr, "bench_shelf: %s done (%.1f s)\n", variants[v].name.c_str(), elapsed(t0));
  }
  // Offsets per fitted variant, learned on actor 0's first frames.
  const std::string note = "Shelf actor " + d.actors[0] + ", frames 0.." + std::to_string(a.learn_frames - 1);
  std::vector<Offsets> off_mid, off_pj, off_med, off_torso;
  const Map map_mid = builtin_map("shelf"), map_pj = builtin_map("shelf_pelvis_joint"), map_torso = shelf_torso_map();
  for (size_t v = 0; v < variants.size(); ++v) {
    if (!variants[v].fit) {
      off_mid.emplace_back();
      off_pj.emplace_back();
      off_med.emplace_back();
      off_torso.emplace_back();
      continue;
    }
    off_mid.push_back(learn_offsets(d, mp, 0, runs[v][0], map_mid.get(), s.learning, false, note));
    off_pj.push_back(learn_offsets(d, mp, 0, runs[v][0], map_pj.get(), s.learning, false, note));
    off_med.push_back(learn_offsets(d, mp, 0, runs[v][0], map_mid.get(), s.learning, true, note));
    off_torso.push_back(learn_offsets(d, mp, 0, runs[v][0], map_torso.get(), s.learning, false, note));
  }

  // ---- main tables ----
  Table mean(header("variant", cols, "frames fitted (all actors)"));
  Table pcp(header("variant", cols));
  // A row: the mean error with predictor m (m2 in parentheses) and PCP with
  // predictor p (p2 in parentheses).
  struct RowPreds {
    Predictor m;
    const Predictor* m2;
    Predictor p;
    const Predictor* p2;
    bool offsets;
  };
  auto add_row = [&](size_t v, const RowPreds& r, const std::string& label) {
    std::vector<std::string> rm{label}, rp{label};
    long fitted = 0, attempted = 0;
    for (const Col& c : cols) {
      const ActorRun& run = runs[v][c.actor];
      const ActorScore x = score(d, c.actor, run, r.m, c.keep), y = score(d, c.actor, run, r.p, c.keep);
      std::string cell = mm(x.mean13_mm()), pcell = pct(y.pcp());
      if (r.m2) cell += " (" + mm(score(d, c.actor, run, *r.m2, c.keep).mean13_mm()) + ")";
      if (x.coverage13() < 0.995) cell += " [" + pct(x.coverage13()) + " %]";
      if (r.p2) pcell += " (" + pct(score(d, c.actor, run, *r.p2, c.keep).pcp()) + ")";
      if (r.offsets && !c.held_out) cell = pcell = "(learning frames)";
      rm.push_back(cell);
      rp.push_back(pcell);
    }
    for (size_t i = 0; i < A; ++i)
      for (size_t f = 0; f < d.frames.size(); ++f) {
        attempted += std::isfinite(d.gt[i][f][0]);
        fitted += runs[v][i].ran[f] && (runs[v][i].frames[f].fitted || !variants[v].fit);
      }
    rm.push_back(std::to_string(fitted) + " / " + std::to_string(attempted));
    mean.row(rm);
    pcp.row(rp);
  };
  const Predictor tri_mid = triangulation_predictor(true), tri_kp = triangulation_predictor(false);
  const Predictor pj_head = fit_predictor(mp, layout, "shelf_pelvis_joint", d.truth_joints, nullptr, true);
  for (size_t v = 0; v < variants.size(); ++v) {
    if (!variants[v].fit)
      add_row(v, {tri_kp, &tri_mid, tri_kp, nullptr, false}, variants[v].name);
    else
      add_row(v, {mid, &pj, pj_head, &pj, false}, variants[v].name);
  }
  for (size_t v = 0; v < variants.size(); ++v) {
    if (!variants[v].fit) continue;
    const Predictor p_pj = fit_predictor(mp, layout, "shelf_pelvis_joint", d.truth_joints, off_pj[v].get());
    const Predictor p_mid = fit_predictor(mp, layout, "shelf", d.truth_joints, off_mid[v].get());
    add_row(v, {p_mid, &p_pj, p_mid, nullptr, true}, variants[v].name + " + offsets");
  }
  for (size_t v = 0; v < variants.size(); ++v) {
    if (!variants[v].fit) continue;
    const Predictor p_t = fit_predictor(mp, layout, "shelf", d.truth_joints, off_torso[v].get());
    add_row(v, {p_t, nullptr, p_t, nullptr, true}, variants[v].name + " + offsets on hips, neck, head only");
  }
  {
    const size_t v = 2;  // defaults, median offsets
    const Predictor p_med = fit_predictor(mp, layout, "shelf", d.truth_joints, off_med[v].get());
    add_row(v, {p_med, nullptr, p_med, nullptr, true}, variants[v].name + " + offsets (median)");
  }

  md << "Oracle assignment: in each view the detection whose 12 limb keypoints (confidence >= 0.1) lie nearest, "
        "by median pixel distance, to the actor's projected ground truth, one detection per actor per view (greedy "
        "from the best match), accepted within a quarter of the projected torso length (at least 10 px). "
     << d.oracle.assigned << " of " << d.oracle.view_slots << " actor views got a detection ("
     << d.oracle.rejected << " rejected as poor matches; median match "
     << fmt("%.1f", median(d.oracle.match_px)) << " px); " << d.oracle.too_few_views << " of " << d.oracle.actor_frames
     << " actor frames were left with fewer than two views (no prediction: every limb counts wrong in PCP).\n\n";
  md << "#### 13-joint mean error (mm)\n\nMean over the 12 limb joints and the pelvis of every frame where the "
        "actor is annotated and predicted. Fitted rows: pelvis = the midpoint of the fitted hip joints, which is "
        "how Shelf annotates its pelvis (in parentheses: the model's pelvis joint, ~9.5 cm above that midpoint, "
        "a different point); triangulation rows: "
        "pelvis = BODY_25's MidHip (in parentheses: the midpoint of the triangulated hips). "
        "[x %] = share of the 13 joints present when below 99.5 %. \"+ offsets\" rows: learned on actor "
     << d.actors[0] << "'s frames 0.." << a.learn_frames - 1 << " only and scored on the others; pelvis = the "
        "midpoint of the corrected hips (map `shelf`; in parentheses the pelvis joint with its own offset, map "
        "`shelf_pelvis_joint`); \"hips, neck, head only\": offsets learned for the hips, neck and head joints alone, the "
        "limbs as fitted, pelvis = midpoint of the corrected hips.\n\n"
     << mean.str() << "\n#### PCP (%, 10 limbs, α = 0.5)\n\nFitted rows: bottom and top of the head from the "
        "fitted BODY_25 nose, ears and shoulders by VoxelPose's rule, as for triangulation (in parentheses: the "
        "model's neck and head joints, map `shelf_pelvis_joint`); \"+ offsets\" rows: the neck and head joints "
        "with their offsets (map `shelf`).\n\n" << pcp.str();

  // ---- per limb group PCP over actors 0-2 (the field's table) ----
  {
    Table t({"variant", "head", "torso", "upper arms", "lower arms", "upper legs", "lower legs", "average (actors " +
                                                                                                  d.actors[0] + "-" + d.actors[std::min<size_t>(2, A - 1)] + ")"});
    const int groups[6][2] = {{8, 8}, {9, 9}, {5, 6}, {4, 7}, {1, 2}, {0, 3}};
    for (size_t v : {0, 2, 3, 4}) {
      const Predictor& p = variants[v].fit ? pj_head : tri_kp;
      std::vector<std::string> r{variants[v].name};
      std::vector<ActorScore> per;
      for (size_t i = 0; i < std::min<size_t>(3, A); ++i) {
        ActorScore x = score(d, i, runs[v][i], p, s.all);
        if (x.gt_frames > 0) per.push_back(x);
      }
      for (auto& g : groups) {
        double sum = 0;
        for (auto& x : per) sum += 0.5 * (x.limb_pcp(g[0]) + x.limb_pcp(g[1]));
        r.push_back(pct(sum / per.size()));
      }
      double avg = 0;
      for (auto& x : per) avg += x.pcp();
      r.push_back(pct(avg / per.size()));
      t.row(r);
    }
    md << "\nPer limb group (VoxelPose's groups; mean of the per-actor PCP over actors " << d.actors[0] << "-"
       << d.actors[std::min<size_t>(2, A - 1)] << ", all frames):\n\n" << t.str();
  }

  // ---- per joint errors ----
  {
    const Predictor p_off = fit_predictor(mp, layout, "shelf_pelvis_joint", d.truth_joints, off_pj[2].get());
    ActorScore tri0 = score(d, 0, runs[0][0], tri_kp, s.held), fit0 = score(d, 0, runs[2][0], pj, s.held),
               off0 = score(d, 0, runs[2][0], p_off, s.held), fitx, offx;
    for (size_t i = 1; i < A; ++i) {
      fitx += score(d, i, runs[2][i], pj, s.all);
      offx += score(d, i, runs[2][i], p_off, s.all);
    }
    const std::string h = "actor " + d.actors[0] + " frames " + std::to_string(a.learn_frames) + "+";
    Table t({"Shelf joint", "fitted point", "triangulation, " + h, "fit, " + h, "fit + offsets, " + h,
             "fit, other actors", "fit + offsets, other actors"});
    const char* pts[15] = {"right_ankle", "right_knee", "right_hip", "left_hip", "left_knee", "left_ankle",
                           "right_wrist", "right_elbow", "right_shoulder", "left_shoulder", "left_elbow",
                           "left_wrist", "neck", "head", "pelvis"};
    for (int j = 0; j < 15; ++j)
      t.row({d.truth_joints[j], std::string("joint:") + pts[j], mm(tri0.joint_mm(j)), mm(fit0.joint_mm(j)),
             mm(off0.joint_mm(j)), mm(fitx.joint_mm(j)), mm(offx.joint_mm(j))});
    // Shelf's own pelvis rule on the fit: the midpoint of the fitted (and corrected) hips.
    const Predictor p_off_mid = fit_predictor(mp, layout, "shelf", d.truth_joints, off_mid[2].get());
    ActorScore fit0m = score(d, 0, runs[2][0], mid, s.held), off0m = score(d, 0, runs[2][0], p_off_mid, s.held),
               fitxm, offxm;
    for (size_t i = 1; i < A; ++i) {
      fitxm += score(d, i, runs[2][i], mid, s.all);
      offxm += score(d, i, runs[2][i], p_off_mid, s.all);
    }
    t.row({d.truth_joints[14], "midpoint of the hip joints", mm(tri0.joint_mm(14)), mm(fit0m.joint_mm(14)),
           mm(off0m.joint_mm(14)), mm(fitxm.joint_mm(14)), mm(offxm.joint_mm(14))});
    md << "\n#### Per-joint mean error (mm), fit at the defaults\n\nTriangulation: BODY_25 keypoints as mapped "
          "above (bottom/top of head by VoxelPose's rule). Fit: map `shelf_pelvis_joint`; offsets learned on "
          "actor " << d.actors[0] << "'s frames 0.." << a.learn_frames - 1 << ".\n\n" << t.str();
  }
  md << per_actor_joint_tables(d, runs[2], mid, s.held, "frames " + std::to_string(a.learn_frames) + "+");

  // ---- body-frame offsets: where the detector, the model and the annotation put each joint ----
  {
    std::vector<Mean3> fit_gt(15), det_gt(15), fit_det(15);
    Mean3 pelvis_mid, rest;
    const Predictor tri_joints = tri_kp;
    for (size_t f = 0; f < d.frames.size(); ++f) {
      const FrameOut& fo = runs[2][0].frames[f];
      if (!runs[2][0].ran[f] || !fo.fitted || !std::isfinite(d.gt[0][f][0])) continue;
      const std::vector<double> pf = pj(fo), pd = tri_joints(runs[0][0].frames[f]);
      const double* g = d.gt[0][f].data();
      for (int j = 0; j < 15; ++j) {
        fit_gt[j].add(in_body_frame(fo.pose, &pf[3 * j], g + 3 * j).data());
        if (!pd.empty()) {
          det_gt[j].add(in_body_frame(fo.pose, &pd[3 * j], g + 3 * j).data());
          fit_det[j].add(in_body_frame(fo.pose, &pf[3 * j], &pd[3 * j]).data());
        }
      }
      double mh[3];
      for (int c = 0; c < 3; ++c) mh[c] = 0.5 * (fo.points[3 * 1 + c] + fo.points[3 * 2 + c]);
      pelvis_mid.add(in_body_frame(fo.pose, &fo.points[0], mh).data());
    }
    {
      std::vector<double> joints(72), zero(72, 0.0);
      const int nv = mvfit_model_num_vertices(mp);
      std::vector<double> verts(3 * static_cast<size_t>(nv));
      check(mvfit_model_forward(mp, nullptr, 0, zero.data(), zero.data(), verts.data(), verts.size(), joints.data(), 72),
            "rest pose");
      const double mh[3] = {0.5 * (joints[3] + joints[6]), 0.5 * (joints[4] + joints[7]), 0.5 * (joints[5] + joints[8])};
      const double v[3] = {joints[0] - mh[0], joints[1] - mh[1], joints[2] - mh[2]};
      rest.add(v);
    }
    auto xyz = [](const Mean3& m) {
      return fmt("%+.0f", 1000 * m.get(0)) + ", " + fmt("%+.0f", 1000 * m.get(1)) + ", " + fmt("%+.0f", 1000 * m.get(2));
    };
    Table t({"Shelf joint", "fitted − truth (x, y, z mm)", "detections − truth", "fitted − detections"});
    for (int j = 0; j < 15; ++j) t.row({d.truth_joints[j], xyz(fit_gt[j]), xyz(det_gt[j]), xyz(fit_det[j])});
    md << "\n#### Where the annotation, the detector and the model put each joint\n\nMean offsets in the fitted "
          "body's frame (x = the person's left, y = up, z = forward; the fit's global orientation), actor "
       << d.actors[0] << ", all " << fit_gt[0].n << " fitted frames, fit at the defaults, map "
          "`shelf_pelvis_joint`. Detections = the weighted triangulation of the BODY_25 keypoints (pelvis: "
          "MidHip; bottom/top of head: VoxelPose's rule from nose, ears and shoulders, not detected points).\n\n"
       << t.str() << "\nThe model's pelvis joint relative to the midpoint of its hip joints: " << xyz(pelvis_mid)
       << " mm in the fitted frames (the mannequin at rest, mean shape: " << xyz(rest) << " mm).\n";
  }

  // ---- the learned offsets ----
  {
    Table t({"point", "frame joint", "offset (x, y, z mm)", "|offset| (mm)", "frames", "RMS before → after (mm)"});
    size_t n = 0;
    check(mvfit_offsets_count(&n, off_mid[2].get()), "offsets");
    for (size_t i = 0; i < n; ++i) {
      mvfit_offset_info info;
      info.version = MVFIT_OFFSET_INFO_VERSION;
      check(mvfit_offsets_get(&info, off_mid[2].get(), i), "offset");
      const char* fj = "";
      mvfit_model_joint_name(mp, info.frame_joint, &fj);
      const double norm = std::sqrt(info.offset[0] * info.offset[0] + info.offset[1] * info.offset[1] +
                                    info.offset[2] * info.offset[2]);
      t.row({std::string("`") + info.point + "`", fj,
             fmt("%+.0f", 1000 * info.offset[0]) + ", " + fmt("%+.0f", 1000 * info.offset[1]) + ", " +
                 fmt("%+.0f", 1000 * info.offset[2]),
             mm(1000 * norm), std::to_string(info.samples),
             mm(1000 * info.rms_before) + " → " + mm(1000 * info.rms_after)});
    }
    md << "\n#### The learned offsets (fit at the defaults, map `shelf`, actor " << d.actors[0] << ", frames 0.."
       << a.learn_frames - 1 << ")\n\nEach offset is in its frame joint's local axes (at rest: x = left, y = up, "
          "z = forward). Pelvis = midpoint of the corrected hips (no offset of its own).\n\n" << t.str();
  }
  {
    std::vector<FrameOut> frames;
    std::vector<std::vector<double>> kp;
    for (size_t f = 0; f < d.frames.size(); ++f)
      if (runs[2][0].ran[f] && runs[2][0].frames[f].fitted) {
        frames.push_back(runs[2][0].frames[f]);
        kp.push_back(d.kp2d[0][f]);
      }
    md << "\n#### BODY_25 keypoints on the model (actor " << d.actors[0] << ", all " << frames.size()
       << " fitted frames, fit at the defaults)\n\nAs for the Pose2Sim demo below: reprojection of the fitted "
          "keypoints against the oracle-assigned detections (confidence >= 0.3), and where the triangulated "
          "detections sit relative to the fitted keypoints.\n\n"
       << keypoint_offset_table(mp, layout, d.rig.get(), frames, kp);
  }
  md << multi_report(d, mp,
                     {{variants[1].name, &runs[1], tri_kp, tri_kp},
                      {variants[3].name, &runs[3], pj_head, pj},
                      {variants[2].name, &runs[2], pj_head, pj}});
  if (a.sweep)
    md << "\n#### The keypoint offsets\n\nBODY_25's hips (LHip, RHip and MidHip, their midpoint) and "
          "shoulders (with the neck, their midpoint) with another offset from the model's joints, one kind at a time (the others as "
          "built in), fitted at the defaults; scored on actor " << d.actors[0]
       << "'s learning frames only (pelvis = midpoint of the fitted hips). The built-in layouts use the best "
          "(docs/layouts.md).\n\n" << sweep.str()
       << "\n#### The take refinement's weights\n\nOne `MVFIT_TAKE_PARAM_*` at a time moved from its default "
          "(include/mvfit/take.h), everything else at the CLI's defaults; actor " << d.actors[0]
       << ", pelvis = midpoint of the fitted hips. Only the learning frames may choose a default; the held-out "
          "column shows whether a choice carries over.\n\n" << take_sweep;
  std::fprintf(stderr, "bench_shelf: Shelf done (%.1f s)\n", elapsed(t0));
  return md.str();
}

}  // namespace shelf
