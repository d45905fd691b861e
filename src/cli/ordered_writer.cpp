#include "ordered_writer.hpp"

#include <utility>

namespace mvcli {

OrderedWriter::OrderedWriter(std::function<void(FrameResult&)> write, size_t capacity)
    : write_(std::move(write)), capacity_(capacity > 0 ? capacity : 1), thread_([this] { run(); }) {}

OrderedWriter::~OrderedWriter() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
    changed_.notify_all();
  }
  thread_.join();
}

void OrderedWriter::rethrow() {
  if (error_) std::rethrow_exception(error_);
}

void OrderedWriter::push(FrameResult r) {
  std::unique_lock<std::mutex> lock(m_);
  changed_.wait(lock, [&] { return error_ || queue_.size() < capacity_; });
  rethrow();
  queue_.push_back(std::move(r));
  changed_.notify_all();
}

void OrderedWriter::finish() {
  std::unique_lock<std::mutex> lock(m_);
  changed_.wait(lock, [&] { return error_ || (queue_.empty() && !busy_); });
  rethrow();
}

void OrderedWriter::run() {
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    std::exception_ptr e;
    {
      FrameResult r = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      changed_.notify_all();  // room for the next push
      lock.unlock();
      try {
        write_(r);
      } catch (...) {
        e = std::current_exception();
      }
    }  // r freed before the lock is taken again
    lock.lock();
    busy_ = false;
    if (e) {
      error_ = e;  // no frame after a failed one is written
      queue_.clear();
      changed_.notify_all();
      return;
    }
    changed_.notify_all();
  }
}

}  // namespace mvcli
