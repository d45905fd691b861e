#include "pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "fit_pool.hpp"
#include "frame_eval.hpp"
#include "ordered_writer.hpp"
#include "progress.hpp"
#include "refine.hpp"
#include "report.hpp"
#include "running_median.hpp"
#include "take_outputs.hpp"
#include "writers.hpp"

namespace mvcli {

namespace {

// Per-part errors of a whole-body layout, frame by frame.
class PartErrors {
 public:
  explicit PartErrors(const mvfit_layout* layout) {
    size_t k = 0;
    if (mvfit_layout_parts(nullptr, 0, &k, layout) != 0) return;
    part_.resize(k);
    if (k == 0 || mvfit_layout_parts(part_.data(), k, &k, layout) != 0) part_.clear();
    const bool whole = std::any_of(part_.begin(), part_.end(), [](int32_t p) { return p != MVFIT_PART_BODY; });
    if (!whole) part_.clear();
    seen_.assign(part_.size(), false);
  }
  void add(const std::vector<double>& err_mm) {
    if (part_.empty() || err_mm.size() != part_.size()) return;
    double sum[4] = {0, 0, 0, 0};
    int n[4] = {0, 0, 0, 0};
    for (size_t k = 0; k < part_.size(); ++k)
      if (std::isfinite(err_mm[k]) && part_[k] >= 0 && part_[k] < 4) {
        sum[part_[k]] += err_mm[k];
        ++n[part_[k]];
        seen_[k] = true;
      }
    for (int p = 0; p < 4; ++p)
      if (n[p]) per_frame_[p].add(sum[p] / n[p]);
  }
  std::vector<PartSummary> summary() const {
    static const char* const names[4] = {"body", "left hand", "right hand", "face"};
    std::vector<PartSummary> out;
    for (int p = 0; p < 4 && !part_.empty(); ++p) {
      PartSummary ps;
      ps.name = names[p];
      for (size_t k = 0; k < part_.size(); ++k)
        if (part_[k] == p) ps.keypoints++, ps.attached += seen_[k];
      ps.median_mm = per_frame_[p].median();
      if (ps.keypoints) out.push_back(ps);
    }
    return out;
  }

 private:
  std::vector<int32_t> part_;
  std::vector<bool> seen_;
  RunningMedian per_frame_[4];
};

}  // namespace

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
    report = std::make_unique<Report>(cap, layout, ri, out);
  }

  Summary s;
  s.frames = static_cast<long>(F);
  PartErrors parts(layout);
  s.threads = pool.threads();
  RunningMedian reproj, mpjpe;
  // Every frame once final, in frame order.
  auto finalize = [&](FrameResult& r) {
    if (r.fitted) {
      reproj.add(r.reproj_px);
      mpjpe.add(r.mpjpe_tri_mm);
      parts.add(r.kp_err_mm);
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

  // With the refinement, frames are written on a thread of their own (in frame
  // order) while this one refines the next window: at most a window waits.
  // Declared after what it writes into, so it stops first on an error.
  std::unique_ptr<OrderedWriter> writer;
  if (refine)
    writer = std::make_unique<OrderedWriter>(
        [&](FrameResult& r) {
          emitter.emit(r);
          finalize(r);
        },
        in.refine_window > 0 ? static_cast<size_t>(in.refine_window) : 512);

  Progress bar(ro.fit ? "fitting" : "triangulating", s.frames, stderr_is_tty());
  // Frames fitted but not yet final (waiting for their refinement window).
  std::deque<FrameResult> pending;
  size_t next_final = 0;  // take index of the oldest pending frame
  auto flush = [&](size_t n) {
    for (size_t q = 0; q < n; ++q) {
      FrameResult& r = pending.front();
      if (r.fitted) refiner->apply(next_final, r);
      writer->push(std::move(r));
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
      pool.yield(true);
      const size_t n = refiner->step(false);
      pool.yield(false);
      flush(n);
    } else {
      finalize(r);
    }
    bar.update(static_cast<long>(f + 1));
  }
  if (refiner) flush(refiner->step(true));
  if (writer) writer->finish();
  bar.finish();
  s.median_reproj_px = reproj.median();
  s.median_mpjpe_tri_mm = mpjpe.median();
  s.parts = parts.summary();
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
    for (const PartSummary& p : s.parts) {
      if (p.attached == 0) {
        std::printf("  %-10s no keypoint both detected and attached to the model (of %zu)\n", p.name.c_str(), p.keypoints);
        continue;
      }
      std::printf("  %-10s %.1f mm (%zu of %zu keypoints detected and attached)\n", p.name.c_str(), p.median_mm, p.attached,
                  p.keypoints);
    }
  }
  std::printf("speed: %.1f frames/s (%.2f s, %d threads)\n", s.fps, s.seconds, s.threads);
  std::printf("outputs: %s\n", out.c_str());
}

}  // namespace mvcli
