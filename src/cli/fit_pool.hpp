// Triangulation and per-frame fits on every core, results in frame order.
//
// A take's frames are independent once its shape is held: every worker first
// fits the take's opening frames until its fitter holds the shape (the same
// frames, so the same shape; worker 0 keeps those results), then takes chunks
// of kChunk frames, each started cold (both stages, the held shape) and
// warm-started within. Chunk boundaries do not depend on the number of
// workers, so the results do not either. Workers run at most a bounded number
// of chunks ahead of the consumer: memory is bounded whatever the take's length.
#pragma once

#include <functional>
#include <memory>

#include "pipeline.hpp"

namespace mvcli {

class FramePool {
 public:
  // Frames of one chunk of the take (after its opening frames).
  static constexpr size_t kChunk = 64;

  // fit false: triangulation only. emit (may be empty): called by the worker
  // on each frame once it is fitted (when nothing else changes it later).
  FramePool(const Capture& cap, const mvfit_rig* rig, const mvfit_layout* layout, const mvfit_model* model,
            const InputArgs& in, bool fit, int threads, std::function<void(FrameResult&)> emit);
  ~FramePool();
  // A fitter with the pool's configuration (for the take refinement).
  const mvfit_fitter* config() const;
  int threads() const;
  // Starts the workers.
  void start();
  // The next frame in order (blocks); rethrows a worker's error.
  FrameResult next();
  // While on, the last worker (of two or more) waits between frames: the
  // take refinement, whose factorizations are serial, then has a core of its
  // own. Which worker fits a frame does not change its result.
  void yield(bool on);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Worker threads for --threads N (0: every core).
int worker_count(int requested);

}  // namespace mvcli
