#include "multi_report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "multi.hpp"
#include "report.hpp"

namespace shelf {

namespace {

// Where the per-frame fits' time goes: per fit, means of the result summaries.
std::string fit_table(const std::vector<std::pair<std::string, const FitStats*>>& rows) {
  Table t({"per-frame fits", "fits", "warm", "stage 1 ran", "pre-solve it 1 + 2", "Ipopt it 1 + 2",
           "Ipopt ran 1 + 2", "Ipopt ms 1 + 2", "ms per fit (wall)", "keypoint error mm"});
  for (const auto& [name, sp] : rows) {
    const FitStats& s = *sp;
    const double n = static_cast<double>(std::max(1L, s.fits));
    auto pair = [&](const char* f, double a, double b) { return fmt(f, a / n) + " + " + fmt(f, b / n); };
    t.row({name, std::to_string(s.fits), fmt("%.1f %%", 100 * s.warm / n), fmt("%.1f %%", 100 * s.stage1_ran / n),
           pair("%.2f", s.presolve1_it, s.presolve2_it), pair("%.2f", s.stage1_it, s.stage2_it),
           fmt("%.1f %%", 100 * s.stage1_ipopt / n) + " + " + fmt("%.1f %%", 100 * s.stage2_ipopt / n),
           pair("%.3f", 1e3 * s.stage1_s, 1e3 * s.stage2_s), fmt("%.3f", 1e3 * s.total_s / n),
           fmt("%.1f", 1e3 * s.mpjpe_sum / n)});
  }
  return t.str();
}

}  // namespace

std::string multi_report(const ShelfData& d, const mvfit_model* mp, const std::vector<OracleRow>& oracle,
                         bool speed_only) {
  const mvfit_layout* layout = d.layout.get();
  const size_t A = d.actors.size(), A3 = std::min<size_t>(3, A);
  const Predictor tri = triangulation_predictor(false);
  // Mean error with Shelf's pelvis rule (the midpoint of the fitted hips), as the oracle tables.
  const Predictor mid = fit_predictor(mp, layout, "shelf", d.truth_joints);
  const Predictor pj_head = fit_predictor(mp, layout, "shelf_pelvis_joint", d.truth_joints, nullptr, true);
  struct Variant {
    MultiOptions o;
    MultiRun run;
  };
  std::vector<Variant> vs = {
      {{"association + robust triangulation (no fit)", false, false}, {}},
      {{"association + per-frame fits (`--no-refine`)", true, false}, {}},
      {{"... with Ipopt after every pre-solve (`EXP_PRESOLVE_CERTIFY` 0)", true, false, 25, false}, {}},
      {{"association + fits + take refinement (defaults)", true, true}, {}}};
  if (speed_only) vs.pop_back();
  for (Variant& v : vs) {
    v.run = run_multi(d, mp, v.o);
    std::fprintf(stderr, "bench_shelf: multi-person %s done (%zu tracks)\n", v.o.name.c_str(), v.run.tracks.size());
  }
  std::vector<std::string> head{"variant"};
  for (size_t i = 0; i < A; ++i) head.push_back("actor " + d.actors[i]);
  head.push_back("average, actors " + d.actors[0] + "-" + d.actors[A3 - 1]);
  Table pcp(head), mean(head);
  head.back() = "tracks";
  Table ids(head);
  auto add = [&](const std::string& name, const std::vector<ActorScore>& sc, const std::vector<int>* sw,
                 size_t tracks) {
    std::vector<std::string> rp{name}, rm{name}, ri{name};
    double avg = 0;
    for (size_t i = 0; i < A; ++i) {
      rp.push_back(fmt("%.1f", 100 * sc[i].pcp()));
      std::string m = fmt("%.1f", sc[i].mean13_mm());
      if (sc[i].coverage13() < 0.995) m += " [" + fmt("%.1f", 100 * sc[i].coverage13()) + " %]";
      rm.push_back(m);
      if (sw) ri.push_back(std::to_string((*sw)[i]));
      if (i < A3) avg += sc[i].pcp() / A3;
    }
    rp.push_back(fmt("%.1f", 100 * avg));
    double m3 = 0;
    for (size_t i = 0; i < A3; ++i) m3 += sc[i].mean13_mm() / A3;
    rm.push_back(fmt("%.1f", m3));
    pcp.row(rp);
    mean.row(rm);
    if (sw) {
      ri.push_back(std::to_string(tracks));
      ids.row(ri);
    }
  };
  for (const OracleRow& o : oracle) {
    std::vector<ActorScore> sp(A), sm(A);
    for (size_t i = 0; i < A; ++i) {
      sp[i] = score(d, i, (*o.runs)[i], o.pcp, [](size_t) { return true; });
      sm[i] = score(d, i, (*o.runs)[i], o.mean, [](size_t) { return true; });
    }
    std::vector<ActorScore> both(A);
    for (size_t i = 0; i < A; ++i) {  // PCP from one predictor, the mean from the other
      both[i] = sp[i];
      for (int j = 0; j < 15; ++j) both[i].joint_sum[j] = sm[i].joint_sum[j], both[i].joint_n[j] = sm[i].joint_n[j];
    }
    add("oracle assignment: " + o.name, both, nullptr, 0);
  }
  for (const Variant& v : vs) {
    std::vector<ActorScore> both(A);
    std::vector<int> sw(A);
    for (size_t i = 0; i < A; ++i) {
      const MultiScore p = score_multi(d, i, v.run, v.o.fit ? pj_head : tri);
      const MultiScore m = score_multi(d, i, v.run, v.o.fit ? mid : tri);
      both[i] = p.score;
      for (int j = 0; j < 15; ++j) both[i].joint_sum[j] = m.score.joint_sum[j], both[i].joint_n[j] = m.score.joint_n[j];
      sw[i] = m.switches;
    }
    add(v.o.name, both, &sw, v.run.tracks.size());
  }
  // Speed: CPU time of mvfit_tracker_add_frame (one thread) and of the refinements.
  const MultiRun& a = vs[0].run;
  const MultiRun& f = vs[1].run;
  const MultiRun& fi = vs[2].run;
  const MultiRun& r = vs.back().run;
  const double F = static_cast<double>(a.frames);
  Table speed({"what", "CPU ms / frame", "frames / s per core"});
  auto srow = [&](const std::string& what, double sec) {
    speed.row({what, fmt("%.2f", 1e3 * sec / F), fmt("%.0f", F / sec)});
  };
  srow("association + robust triangulation + tracking", a.cpu_seconds);
  srow("... + per-frame fits (one body per track)", f.cpu_seconds);
  srow("... + per-frame fits, Ipopt after every pre-solve", fi.cpu_seconds);
  if (!speed_only) {
    srow("take refinement of every track (all its threads)", r.refine_cpu_seconds);
    srow("all of it (`mvfit fit`'s defaults)", r.cpu_seconds + r.refine_cpu_seconds);
  }
  std::ostringstream md;
  md << "\n### Shelf, every actor at once (multi-person association and tracking)\n\n"
     << "All " << a.detections << " detections of the " << a.frames << " frames as shipped ("
     << fmt("%.1f", a.detections / F) << " per frame over " << d.views
     << " views) through `mvfit_tracker` (mvfit/multi.h): association across views, robust triangulation, tracking "
        "with ids, one body per track with its own shape, each track's take refined at the end; no oracle. "
     << fmt("%.2f", a.people / F)
     << " people associated per frame (Shelf annotates fewer than are there). Each annotated actor is scored "
        "against the nearest prediction in its frame (13-joint mean), as VoxelPose and MVPose evaluate; the "
        "oracle rows (the sections above) give each actor its own detections by the ground truth. Fitted rows: "
        "PCP with the head by VoxelPose's rule, mean error with the pelvis as the midpoint of the fitted hips (as in the tables above).\n\n"
     << "#### PCP (%, 10 limbs, α = 0.5)\n\n" << pcp.str() << "\n#### 13-joint mean error (mm)\n\n" << mean.str()
     << "\n#### Identity switches\n\nChanges of the track id matched (within 0.5 m) to an actor between the "
        "frames it was matched; `tracks`: ids given over the take.\n\n"
     << ids.str() << "\n#### Speed\n\nCPU time per frame, one thread (the refinement: all its threads); "
     << fmt("%.2f", a.people / F) << " people and " << fmt("%.1f", a.detections / F)
     << " detections per frame, " << d.views << " views.\n\n" << speed.str()
     << "\nThe per-frame fits (`--no-refine` rows), per fit: warm starts from the track's previous frame, "
        "stage 1 run (cold fits only), iterations of the LM pre-solve and of Ipopt per stage, the fits in which "
        "Ipopt ran (the rest: the pre-solve's point passed Ipopt's acceptable test), Ipopt's time per stage, the "
        "whole fit, the fitted keypoints' mean distance to their targets.\n\n"
     << fit_table({{"defaults", &f.fits}, {"Ipopt after every pre-solve", &fi.fits}});
  return md.str();
}

}  // namespace shelf

namespace shelf {

std::string shelf_multi_only(const std::string& dir, long max_frames, bool speed_only, const std::string& model_path) {
  Model model = open_model(model_path);
  mvfit_model* mp = model.get();
  const ShelfData d = load_shelf(dir, max_frames);
  const mvfit_layout* layout = d.layout.get();
  PipelineOptions tri, per_frame, defaults;
  tri.name = "robust triangulation";
  tri.fit = false;
  per_frame.name = "fit, `--no-refine` (per-frame fits)";
  per_frame.refine = false;
  defaults.name = "fit, defaults (`mvfit fit`: robust, take refinement)";
  std::vector<ActorRun> rt, rp, rd;
  if (speed_only) return multi_report(d, mp, {}, true);
  for (size_t i = 0; i < d.actors.size(); ++i) {
    rt.push_back(run_actor(d, mp, i, tri));
    rp.push_back(run_actor(d, mp, i, per_frame));
    rd.push_back(run_actor(d, mp, i, defaults));
  }
  const Predictor tkp = triangulation_predictor(false);
  const Predictor mid = fit_predictor(mp, layout, "shelf", d.truth_joints);
  const Predictor pj_head = fit_predictor(mp, layout, "shelf_pelvis_joint", d.truth_joints, nullptr, true);
  return multi_report(d, mp, {{tri.name, &rt, tkp, tkp}, {per_frame.name, &rp, pj_head, mid}, {defaults.name, &rd, pj_head, mid}});
}

}  // namespace shelf
