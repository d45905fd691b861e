#include "pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "fit_frame.hpp"
#include "offsets.hpp"
#include "refine.hpp"
#include "overlays.hpp"
#include "progress.hpp"
#include "writers.hpp"

namespace mvcli {

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  double hi = v[m];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

namespace {

// Fewest triangulated keypoints a frame needs before it is worth fitting.
constexpr int kMinKeypoints = 6;

// Median pixel distance between the fitted keypoints projected into each view
// and the detections above min_conf.
double reprojection_px(const mvfit_rig* rig, const Capture& cap, const std::vector<double>& kp2d,
                       const std::vector<double>& model_kp, double min_conf) {
  const int K = cap.num_keypoints;
  std::vector<double> pts = model_kp, px(2 * K), errs;
  for (double& x : pts) if (!std::isfinite(x)) x = 0;
  for (size_t v = 0; v < cap.cameras.size(); ++v) {
    check(mvfit_rig_project(px.data(), nullptr, rig, v, pts.data(), K), kInternal, "project");
    for (int k = 0; k < K; ++k) {
      const double* o = &kp2d[(v * K + k) * 3];
      if (!(o[2] >= min_conf) || !std::isfinite(model_kp[3 * k]) || !std::isfinite(px[2 * k])) continue;
      errs.push_back(std::hypot(px[2 * k] - o[0], px[2 * k + 1] - o[1]));
    }
  }
  return median(errs);
}

double mpjpe_mm(const FrameResult& r) {
  double sum = 0;
  int n = 0;
  for (size_t k = 0; k < r.tri.size(); ++k) {
    if (r.tri[k].status != MVFIT_TRI_OK || !std::isfinite(r.model_kp[3 * k])) continue;
    double d2 = 0;
    for (int c = 0; c < 3; ++c) d2 += std::pow(r.model_kp[3 * k + c] - r.points3d[3 * k + c], 2);
    sum += std::sqrt(d2);
    ++n;
  }
  return n ? 1000.0 * sum / n : kNaN;
}

struct TriFree { void operator()(mvfit_triangulator* t) const { mvfit_triangulator_free(t); } };

}  // namespace

namespace {

// Writes each finished frame's outputs and keeps what the take-level outputs
// (summary, take.glb) need, in frame order.
struct Emitter {
  const Capture& cap;
  const mvfit_rig* rig;
  const mvfit_layout* layout;
  const mvfit_model* model;
  const InputArgs& in;
  const OutputArgs& oa;
  const RunOptions& ro;
  OutputDir& out;
  BodyEval& body;
  Overlays* overlays;
  std::vector<FrameResult>* keep;
  Summary& s;
  std::vector<double> reproj, mpjpe, take_poses, take_trans, last_betas;
  std::vector<long> take_frames;

  void emit(FrameResult& r, size_t f) {
    std::vector<double> verts;
    if (r.fitted) {
      const bool mesh = oa.meshes != "none" || overlays;  // the full mesh only for outputs that show it
      body.evaluate(r.params, mesh ? &verts : nullptr, &r.joints, &r.model_kp);
      if (ro.offsets) apply_offsets(ro.offsets, model, layout, r);
      r.reproj_px = reprojection_px(rig, cap, cap.kp2d[f], r.model_kp, std::max(in.min_confidence, 0.3));
      r.mpjpe_tri_mm = mpjpe_mm(r);
      reproj.push_back(r.reproj_px);
      mpjpe.push_back(r.mpjpe_tri_mm);
    }
    const bool ok = ro.fit ? r.fitted : r.triangulated > 0;
    (ok ? s.fitted : s.skipped)++;
    const std::string name = frame_name(r.frame) + ".json";
    write_easymocap_keypoints3d(out.file("keypoints3d/" + name), r);
    write_mvfit_frame(out.file("frames/" + name), r, cap, layout, ro.fit, ro.offsets_path);
    if (r.fitted) {
      write_easymocap_smpl(out.file("smpl/" + name), r);
      if (oa.meshes != "none") {
        std::string p = out.file("meshes/" + frame_name(r.frame) + "." + oa.meshes);
        check(mvfit_mesh_write(p.c_str(), oa.meshes == "obj" ? MVFIT_MESH_OBJ : MVFIT_MESH_PLY, verts.data(),
                               static_cast<uint32_t>(verts.size() / 3), body.faces().data(),
                               static_cast<uint32_t>(body.faces().size() / 3)),
              kOutput, p);
      }
      if (overlays && (s.fitted - 1) % oa.overlay_every == 0) overlays->write(out, r, verts, body, cap.kp2d[f]);
      take_poses.insert(take_poses.end(), r.params.pose.begin(), r.params.pose.end());
      take_trans.insert(take_trans.end(), r.params.trans.begin(), r.params.trans.end());
      take_frames.push_back(r.frame);
      last_betas = r.params.betas;
    }
    if (keep) keep->push_back(std::move(r));
  }
};

}  // namespace

Summary run_pipeline(const Capture& cap, const mvfit_rig* rig, const mvfit_layout* layout,
                     const mvfit_model* model, const InputArgs& in, const OutputArgs& oa,
                     const RunOptions& ro, OutputDir& out, std::vector<FrameResult>* keep) {
  const int K = cap.num_keypoints;
  const size_t V = cap.cameras.size();
  mvfit_triangulate_options topt = MVFIT_TRIANGULATE_OPTIONS_INIT;
  topt.min_confidence = in.min_confidence;
  topt.robust = in.robust ? 1 : 0;
  mvfit_triangulator* tp = nullptr;
  check(mvfit_triangulator_new(&tp, rig, &topt), kUsage, "triangulation options");
  std::unique_ptr<mvfit_triangulator, TriFree> tri(tp);

  BodyEval body(model, layout);
  std::unique_ptr<FrameFitter> fitter;
  std::unique_ptr<TakeRefiner> refiner;
  std::unique_ptr<Overlays> overlays;
  if (ro.fit) {
    fitter = std::make_unique<FrameFitter>(model, layout, rig, in);
    if (in.refine) refiner = std::make_unique<TakeRefiner>(fitter->handle(), rig, in, ro.fps);
    if (oa.overlay_every > 0)
      overlays = std::make_unique<Overlays>(rig, cap, ro.images ? ro.images : "", oa.wireframe);
  }

  Summary s;
  s.frames = static_cast<long>(cap.frame_numbers.size());
  Emitter em{cap, rig, layout, model, in, oa, ro, out, body, overlays.get(), keep, s, {}, {}, {}, {}, {}, {}};
  // Frames fitted but not yet final (waiting for their refinement window).
  std::deque<std::pair<size_t, FrameResult>> pending;
  size_t next_final = 0;  // take index of the oldest pending frame
  auto flush = [&](size_t n) {
    for (size_t q = 0; q < n; ++q) {
      auto& [f, r] = pending.front();
      if (r.fitted) refiner->apply(next_final, r);
      em.emit(r, f);
      pending.pop_front();
      ++next_final;
    }
    refiner->release(next_final);
  };
  Progress bar(ro.fit ? "fitting" : "triangulating", s.frames, stderr_is_tty());
  auto t0 = std::chrono::steady_clock::now();

  for (size_t f = 0; f < cap.frame_numbers.size(); ++f) {
    check_interrupted();
    FrameResult r;
    r.frame = cap.frame_numbers[f];
    r.points3d.assign(3 * K, kNaN);
    r.tri.resize(K);
    check(mvfit_triangulator_run(r.points3d.data(), r.tri.data(), K, tri.get(), cap.kp2d[f].data(), V, K),
          kInternal, "triangulation of frame " + std::to_string(r.frame));
    for (const auto& t : r.tri) r.triangulated += t.status == MVFIT_TRI_OK;

    if (ro.fit) {
      if (r.triangulated < kMinKeypoints) {
        r.skip_reason = "only " + std::to_string(r.triangulated) + " keypoints triangulated (need " +
                        std::to_string(kMinKeypoints) + ")";
      } else if (fitter->fit(cap.kp2d[f], r)) {
        r.fitted = true;
      }
    } else if (r.triangulated == 0) {
      r.skip_reason = "no keypoint triangulated";
    }
    if (refiner) {
      refiner->add(r.fitted ? fitter->last() : nullptr, masked_observations(cap.kp2d[f], r, V));
      pending.emplace_back(f, std::move(r));
      flush(refiner->step(false));
    } else {
      em.emit(r, f);
    }
    bar.update(static_cast<long>(f + 1));
  }
  if (refiner) flush(refiner->step(true));
  bar.finish();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.fps = s.seconds > 0 ? s.frames / s.seconds : 0;
  s.median_reproj_px = median(em.reproj);
  s.median_mpjpe_tri_mm = median(em.mpjpe);
  const std::vector<double>& take_poses = em.take_poses;
  const std::vector<double>& take_trans = em.take_trans;
  const std::vector<double>& last_betas = em.last_betas;
  const std::vector<long>& take_frames = em.take_frames;
  const char* model_name = "";
  mvfit_model_name(model, &model_name);
  if (ro.fit && s.fitted == 0)
    die(kNoData, "no frame could be fitted (" + std::to_string(s.frames) +
                     " frames; check that --layout matches the detector and the calibration matches the cameras)");
  if (!ro.fit && s.fitted == 0) die(kNoData, "no keypoint could be triangulated in any frame");

  if (ro.fit && !oa.no_glb) {
    // Fitted frames at their own times: skipped frames are held at the previous
    // pose so the animation keeps the capture's timing.
    const long first = take_frames.front(), last = take_frames.back();
    std::vector<double> poses, trans;
    size_t j = 0;
    double up_y = 0, up_z = 0;
    for (long fr = first; fr <= last; ++fr) {
      while (j + 1 < take_frames.size() && take_frames[j + 1] <= fr) ++j;
      poses.insert(poses.end(), take_poses.begin() + 72 * j, take_poses.begin() + 72 * (j + 1));
      trans.insert(trans.end(), take_trans.begin() + 3 * j, take_trans.begin() + 3 * (j + 1));
    }
    for (size_t i = 0; i < take_frames.size(); ++i) {
      // World direction of the model's up axis (second column of R(pose[0:3])).
      const double* aa = &take_poses[72 * i];
      double R[9];
      check(mvfit_rotation_to_matrix(R, aa), kInternal, "rotation");
      up_y += R[4];
      up_z += R[7];
    }
    mvfit_glb_options go = MVFIT_GLB_OPTIONS_INIT;
    go.fps = ro.fps;
    go.z_up = oa.up == "z" || (oa.up == "auto" && std::abs(up_z) > std::abs(up_y));
    std::string p = out.file("take.glb");
    check(mvfit_glb_write_model(p.c_str(), model, last_betas.data(), last_betas.size(), poses.data(),
                                trans.data(), static_cast<uint32_t>(trans.size() / 3), &go),
          kOutput, p);
  }
  write_summary_json(out.file("summary.json"), s, cap, layout, model_name, ro.fit, ro.offsets_path);
  return s;
}

void print_summary(const Summary& s, bool fit, const std::string& out) {
  std::printf("%s %ld frames: %ld %s, %ld skipped\n", fit ? "fitted" : "triangulated", s.frames, s.fitted,
              fit ? "fitted" : "with 3D keypoints", s.skipped);
  if (fit) {
    std::printf("median reprojection error: %.2f px\n", s.median_reproj_px);
    std::printf("median joint error to the triangulation: %.1f mm\n", s.median_mpjpe_tri_mm);
  }
  std::printf("speed: %.1f frames/s (%.2f s)\n", s.fps, s.seconds);
  std::printf("outputs: %s\n", out.c_str());
}

}  // namespace mvcli
