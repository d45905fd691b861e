#include "fit_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "fit_frame.hpp"
#include "frame_source.hpp"

namespace mvcli {
namespace {

// Thrown out of a wait when the pool stops.
struct Stopped {};

// Fewest triangulated keypoints a frame needs before it is worth fitting.
constexpr int kMinKeypoints = 6;

struct TriFree { void operator()(mvfit_triangulator* t) const { mvfit_triangulator_free(t); } };

}  // namespace

int worker_count(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(std::min(hw, 64u)) : 1;
}

struct FramePool::Impl {
  const Capture& cap;
  const mvfit_rig* rig;
  const mvfit_layout* layout;
  const mvfit_model* model;
  const InputArgs& in;
  bool fit;
  int threads;
  std::function<void(FrameResult&)> emit;

  struct Worker {
    std::unique_ptr<FrameFitter> fitter;
    std::unique_ptr<mvfit_triangulator, TriFree> tri;
    std::unique_ptr<FrameReader> reader;
  };
  std::vector<Worker> workers;
  std::vector<std::thread> running;

  // Chunk c covers [begin(c), begin(c + 1)); chunk 0 is the opening frames,
  // known once worker 0 has fitted them.
  std::mutex m;
  std::condition_variable changed;
  size_t opening = 0;        // frames in chunk 0
  bool opening_known = false;
  size_t next_chunk = 1;     // the next chunk a worker takes
  size_t consumed = 0;       // frames handed to the consumer
  size_t chunks_total = 0;
  std::vector<std::vector<FrameResult>> done;  // per chunk, once complete
  std::vector<bool> ready;
  // The person tracked into chunk c (frame_source.hpp), once chunk c - 1 chose.
  std::vector<Track> track;
  std::vector<bool> track_ready;
  std::exception_ptr error;
  bool stop = false;
  std::atomic<bool> yielding{false};  // FramePool::yield

  Impl(const Capture& c, const mvfit_rig* r, const mvfit_layout* l, const mvfit_model* mo, const InputArgs& i, bool f,
       int t, std::function<void(FrameResult&)> e)
      : cap(c), rig(r), layout(l), model(mo), in(i), fit(f), threads(t), emit(std::move(e)) {}

  size_t frames() const { return cap.frame_numbers.size(); }
  size_t begin(size_t c) const { return c == 0 ? 0 : std::min(frames(), opening + (c - 1) * kChunk); }
  size_t chunk_of(size_t f) const { return f < opening ? 0 : 1 + (f - opening) / kChunk; }
  // Chunks in flight at most, beyond the one being consumed; with the take
  // refinement, a window more, so that its frames can be fitted while the
  // window before is refined.
  size_t ahead() const {
    const size_t window = fit && in.refine && in.refine_window > 0 ? static_cast<size_t>(in.refine_window) : 0;
    return 2 * static_cast<size_t>(threads) + 2 + window / kChunk;
  }

  FrameResult process(Worker& w, size_t f, bool cold, bool keep, FrameInput in) {
    const int K = cap.num_keypoints;
    FrameResult r;
    r.index = f;
    r.frame = cap.frame_numbers[f];
    r.kp2d = std::move(in.kp2d);
    if (in.triangulated) {  // by the person selection, with the pool's options
      r.points3d = std::move(in.points3d);
      r.tri = std::move(in.tri);
    } else {
      r.points3d.assign(3 * static_cast<size_t>(K), kNaN);
      r.tri.resize(static_cast<size_t>(K));
      check(mvfit_triangulator_run(r.points3d.data(), r.tri.data(), K, w.tri.get(), r.kp2d.data(),
                                   cap.cameras.size(), K),
            kInternal, "triangulation of frame " + std::to_string(r.frame));
    }
    for (const auto& t : r.tri) r.triangulated += t.status == MVFIT_TRI_OK;
    if (fit) {
      if (r.triangulated < kMinKeypoints)
        r.skip_reason = "only " + std::to_string(r.triangulated) + " keypoints triangulated (need " +
                        std::to_string(kMinKeypoints) + ")";
      else
        w.fitter->fit(r, cold);
    } else if (r.triangulated == 0) {
      r.skip_reason = "no keypoint triangulated";
    }
    if (keep && emit) emit(r);
    return r;
  }

  void publish(size_t c, std::vector<FrameResult> rs) {
    std::lock_guard<std::mutex> lock(m);
    done[c] = std::move(rs);
    ready[c] = true;
    changed.notify_all();
  }

  void run(int id) {
    try {
      Worker& w = workers[static_cast<size_t>(id)];
      // The opening frames, until the fitter holds the shape (every worker,
      // so that every fitter holds the same one; worker 0 keeps the results).
      std::vector<FrameResult> first;
      size_t f = 0;
      Track t;  // tracked from the take's start
      if (fit)
        for (; f < frames() && w.fitter->fits() < kShapeFrames; ++f) {
          if (check_stop()) return;
          w.reader->load(f, 1);
          t = w.reader->select([&] { return t; });
          FrameResult r = process(w, f, false, id == 0, w.reader->take(0));
          if (id == 0) first.push_back(std::move(r));
        }
      // Without fitting, the constructor laid the chunks out and the other
      // workers may already have published some: nothing to redo (re-laying
      // them here lost a published chunk, and the consumer waited forever).
      if (fit && id == 0) {
        std::lock_guard<std::mutex> lock(m);
        opening = f;
        opening_known = true;
        chunks_total = 1 + (frames() - f + kChunk - 1) / kChunk;
        done.resize(chunks_total);
        ready.assign(chunks_total, false);
        track.assign(chunks_total + 1, Track{});
        track_ready.assign(chunks_total + 1, false);
        track[1] = t;
        track_ready[1] = true;
        changed.notify_all();
      } else if (fit) {
        std::unique_lock<std::mutex> lock(m);
        changed.wait(lock, [&] { return opening_known || stop; });
      }
      if (fit && id == 0) publish(0, std::move(first));
      for (;;) {
        size_t c;
        {
          std::unique_lock<std::mutex> lock(m);
          // Bounded: no chunk more than ahead() past the one being consumed.
          changed.wait(lock, [&] { return stop || next_chunk >= chunks_total || next_chunk <= chunk_of_consumed() + ahead(); });
          if (stop || next_chunk >= chunks_total) return;
          c = next_chunk++;
        }
        w.reader->load(begin(c), begin(c + 1) - begin(c));
        Track end = w.reader->select([&] {
          std::unique_lock<std::mutex> lock(m);
          changed.wait(lock, [&] { return stop || track_ready[c]; });
          if (stop) throw Stopped();
          return track[c];
        });
        {
          std::lock_guard<std::mutex> lock(m);
          track[c + 1] = std::move(end);
          track_ready[c + 1] = true;
          changed.notify_all();
        }
        std::vector<FrameResult> rs;
        bool cold = true;  // until the chunk's first successful fit
        for (size_t g = begin(c); g < begin(c + 1); ++g) {
          if (id > 0 && id == threads - 1 && yielding) wait_yield();
          if (check_stop()) return;
          rs.push_back(process(w, g, cold, true, w.reader->take(g - begin(c))));
          cold = cold && !rs.back().fitted;
        }
        publish(c, std::move(rs));
      }
    } catch (const Stopped&) {
      return;  // another worker failed or the run was interrupted
    } catch (...) {
      std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
      stop = true;
      changed.notify_all();
    }
  }

  void wait_yield() {
    std::unique_lock<std::mutex> lock(m);
    changed.wait(lock, [&] { return stop || !yielding; });
  }

  size_t chunk_of_consumed() const { return consumed < frames() ? chunk_of(consumed) : chunks_total; }

  bool check_stop() {
    if (g_interrupted) {
      std::lock_guard<std::mutex> lock(m);
      stop = true;
      changed.notify_all();
    }
    std::lock_guard<std::mutex> lock(m);
    return stop;
  }
};

FramePool::FramePool(const Capture& cap, const mvfit_rig* rig, const mvfit_layout* layout, const mvfit_model* model,
                     const InputArgs& in, bool fit, int threads, std::function<void(FrameResult&)> emit)
    : impl_(std::make_unique<Impl>(cap, rig, layout, model, in, fit, std::max(1, threads), std::move(emit))) {
  mvfit_triangulate_options topt = MVFIT_TRIANGULATE_OPTIONS_INIT;
  topt.min_confidence = in.min_confidence;
  topt.robust = in.robust ? 1 : 0;
  for (int i = 0; i < impl_->threads; ++i) {
    Impl::Worker w;
    mvfit_triangulator* tp = nullptr;
    check(mvfit_triangulator_new(&tp, rig, &topt), kUsage, "triangulation options");
    w.tri.reset(tp);
    if (fit) w.fitter = std::make_unique<FrameFitter>(model, layout, in);
    w.reader = std::make_unique<FrameReader>(cap, rig, in);
    impl_->workers.push_back(std::move(w));
  }
  if (!fit) {  // no opening frames: every chunk of the same size
    impl_->opening_known = true;
    impl_->chunks_total = 1 + (impl_->frames() + kChunk - 1) / kChunk;
    impl_->done.resize(impl_->chunks_total);
    impl_->ready.assign(impl_->chunks_total, false);
    impl_->ready[0] = true;  // chunk 0 is empty
    impl_->track.assign(impl_->chunks_total + 1, Track{});
    impl_->track_ready.assign(impl_->chunks_total + 1, false);
    impl_->track_ready[1] = true;
  }
}

FramePool::~FramePool() {
  {
    std::lock_guard<std::mutex> lock(impl_->m);
    impl_->stop = true;
    impl_->changed.notify_all();
  }
  for (auto& t : impl_->running) t.join();
}

const mvfit_fitter* FramePool::config() const {
  return impl_->workers.front().fitter ? impl_->workers.front().fitter->handle() : nullptr;
}

int FramePool::threads() const { return impl_->threads; }

void FramePool::start() {
  for (int i = 0; i < impl_->threads; ++i) impl_->running.emplace_back([this, i] { impl_->run(i); });
}

void FramePool::yield(bool on) {
  Impl& p = *impl_;
  if (p.yielding.exchange(on) && !on) {
    std::lock_guard<std::mutex> lock(p.m);
    p.changed.notify_all();
  }
}

FrameResult FramePool::next() {
  Impl& p = *impl_;
  std::unique_lock<std::mutex> lock(p.m);
  for (;;) {
    if (p.error) std::rethrow_exception(p.error);
    if (g_interrupted) die(kInterrupted, "interrupted");
    if (p.opening_known && p.consumed < p.frames()) {
      const size_t c = p.chunk_of(p.consumed);
      if (p.ready[c]) {
        FrameResult r = std::move(p.done[c][p.consumed - p.begin(c)]);
        ++p.consumed;
        if (p.consumed == p.begin(c + 1)) p.done[c].clear(), p.done[c].shrink_to_fit();
        p.changed.notify_all();
        return r;
      }
    }
    p.changed.wait_for(lock, std::chrono::milliseconds(200));
  }
}

}  // namespace mvcli
