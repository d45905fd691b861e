// A thread of its own that hands frames, in the order they were pushed, to a
// function (the per-frame files and the take's outputs), so that the take
// refinement's thread never waits on the writing. At most `capacity` frames
// wait: memory stays bounded by a refinement window.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "pipeline.hpp"

namespace mvcli {

class OrderedWriter {
 public:
  OrderedWriter(std::function<void(FrameResult&)> write, size_t capacity);
  // Stops at once (what still waits is dropped: an error is on its way out).
  ~OrderedWriter();
  OrderedWriter(const OrderedWriter&) = delete;
  OrderedWriter& operator=(const OrderedWriter&) = delete;
  // Blocks while `capacity` frames wait; rethrows the writer's error.
  void push(FrameResult r);
  // Waits until every frame pushed is written; rethrows the writer's error.
  void finish();

 private:
  void run();
  void rethrow();  // with m_ held
  std::function<void(FrameResult&)> write_;
  size_t capacity_;
  std::mutex m_;
  std::condition_variable changed_;
  std::deque<FrameResult> queue_;
  bool busy_ = false;  // a frame is being written
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace mvcli
