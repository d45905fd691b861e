// An array for the take refinement's large buffers (the factor, the Hessian
// values: ~30-140 MB for 1 000 frames). Memory comes straight from mmap with
// transparent huge pages asked for (madvise), so its first touch costs a fault
// per 2 MB instead of per 4 KB: in the VMs this runs on, 4 KB faults were a
// third of a 1 000-frame refinement's samples (perf, 2026-12-17). resize()
// only grows, never copies or initializes: contents after a resize are
// unspecified (zero when fresh from the kernel), as the callers overwrite them.
#pragma once

#include <cstddef>
#include <utility>

namespace mvfit {

class BigBuffer {
 public:
  BigBuffer() = default;
  ~BigBuffer();
  BigBuffer(const BigBuffer&) = delete;
  BigBuffer& operator=(const BigBuffer&) = delete;
  BigBuffer(BigBuffer&& o) noexcept { swap(o); }
  BigBuffer& operator=(BigBuffer&& o) noexcept {
    swap(o);
    return *this;
  }
  // Throws std::bad_alloc when the memory cannot be mapped.
  void reserve_bytes(size_t bytes);
  void* data() const { return p_; }
  size_t capacity_bytes() const { return cap_; }
  void swap(BigBuffer& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(cap_, o.cap_);
  }

 private:
  void* p_ = nullptr;
  size_t cap_ = 0;
};

template <class T>
class BigArray {
 public:
  void resize(size_t n) {
    buf_.reserve_bytes(n * sizeof(T));
    n_ = n;
  }
  size_t size() const { return n_; }
  T* data() { return static_cast<T*>(buf_.data()); }
  const T* data() const { return static_cast<const T*>(buf_.data()); }
  T& operator[](size_t i) { return data()[i]; }
  const T& operator[](size_t i) const { return data()[i]; }
  T* begin() { return data(); }
  T* end() { return data() + n_; }
  void swap(BigArray& o) noexcept {
    buf_.swap(o.buf_);
    std::swap(n_, o.n_);
  }

 private:
  BigBuffer buf_;
  size_t n_ = 0;
};

}  // namespace mvfit
