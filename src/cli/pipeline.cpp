#include "pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "fit_pool.hpp"
#include "frame_eval.hpp"
#include "progress.hpp"
#include "refine.hpp"
#include "report.hpp"
#include "take_outputs.hpp"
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

Summary run_pipeline(const Capture& cap, const mvfit_rig* rig, const mvfit_layout* layout,
                     const mvfit_model* model, const InputArgs& in, const OutputArgs& oa,
                     const RunOptions& ro, OutputDir& out, std::vector<FrameResult>* keep) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t F = cap.frame_numbers.size(), V = cap.cameras.size();
  const bool refine = ro.fit && in.refine;
  FrameEmitter emitter(cap, rig, layout, model, in, oa, ro, out);
  emitter.make_folders();
  // Without a refinement a fitted frame is final at once: its workers write it.
  std::function<void(FrameResult&)> emit_in_worker;
  if (!refine) emit_in_worker = [&](FrameResult& r) { emitter.emit(r); };
  FramePool pool(cap, rig, layout, model, in, ro.fit, worker_count(oa.threads), emit_in_worker);
  std::unique_ptr<TakeRefiner> refiner;
  if (refine) refiner = std::make_unique<TakeRefiner>(pool.config(), rig, in, ro.fps);
  TakeOutputs take(cap, layout, model, oa, ro, out);
  std::unique_ptr<Report> report;
  if (!oa.no_report) {
    const char* model_name = "";
    mvfit_model_name(model, &model_name);
    ReportInputs ri{ro.command, in.calib, in.keypoints, mvfit_layout_name(layout), model_name, ro.offsets_path,
                    oa.markers, refine};
    report = std::make_unique<Report>(cap, layout, ri);
  }

  Summary s;
  s.frames = static_cast<long>(F);
  s.threads = pool.threads();
  std::vector<double> reproj, mpjpe;
  // Every frame once final, in frame order.
  auto finalize = [&](FrameResult& r) {
    if (r.fitted) {
      reproj.push_back(r.reproj_px);
      mpjpe.push_back(r.mpjpe_tri_mm);
    }
    ((ro.fit ? r.fitted : r.triangulated > 0) ? s.fitted : s.skipped)++;
    take.add(r);
    if (report) report->add(r);
    if (ro.observe) ro.observe(r);
    if (keep) {
      r.result.reset();
      r.kp2d = std::vector<double>();
      keep->push_back(std::move(r));
    }
  };

  Progress bar(ro.fit ? "fitting" : "triangulating", s.frames, stderr_is_tty());
  // Frames fitted but not yet final (waiting for their refinement window).
  std::deque<FrameResult> pending;
  size_t next_final = 0;  // take index of the oldest pending frame
  auto flush = [&](size_t n) {
    for (size_t q = 0; q < n; ++q) {
      FrameResult& r = pending.front();
      if (r.fitted) refiner->apply(next_final, r);
      emitter.emit(r);
      finalize(r);
      pending.pop_front();
      ++next_final;
    }
    refiner->release(next_final);
  };
  pool.start();
  for (size_t f = 0; f < F; ++f) {
    FrameResult r = pool.next();
    if (refiner) {
      refiner->add(r.fitted ? r.result.get() : nullptr, masked_observations(r.kp2d, r, V));
      pending.push_back(std::move(r));
      flush(refiner->step(false));
    } else {
      finalize(r);
    }
    bar.update(static_cast<long>(f + 1));
  }
  if (refiner) flush(refiner->step(true));
  bar.finish();
  s.median_reproj_px = median(reproj);
  s.median_mpjpe_tri_mm = median(mpjpe);
  if (ro.fit && s.fitted == 0)
    die(kNoData, "no frame could be fitted (" + std::to_string(s.frames) +
                     " frames; check that --layout matches the detector and the calibration matches the cameras)");
  if (!ro.fit && s.fitted == 0) die(kNoData, "no keypoint could be triangulated in any frame");
  take.finish();
  s.seconds = ro.read_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.fps = s.seconds > 0 ? s.frames / s.seconds : 0;
  const char* model_name = "";
  mvfit_model_name(model, &model_name);
  if (report) report->write(out, s, take.up());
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
  std::printf("speed: %.1f frames/s (%.2f s, %d threads)\n", s.fps, s.seconds, s.threads);
  std::printf("outputs: %s\n", out.c_str());
}

}  // namespace mvcli
