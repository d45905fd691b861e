#include "core/common/big_array.hpp"

#include <sys/mman.h>

#include <new>

namespace mvfit {

namespace {
constexpr size_t kHuge = size_t{2} << 20;  // x86-64's transparent huge page
}

BigBuffer::~BigBuffer() {
  if (p_) munmap(p_, cap_);
}

void BigBuffer::reserve_bytes(size_t bytes) {
  if (bytes <= cap_) return;
  const size_t cap = (bytes + kHuge - 1) / kHuge * kHuge;
  // Over-map by one huge page and trim, so the array starts on a 2 MB
  // boundary and every page of it can be a huge one.
  void* raw = mmap(nullptr, cap + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  char* base = static_cast<char*>(raw);
  const size_t lead = (kHuge - reinterpret_cast<size_t>(base) % kHuge) % kHuge;
  if (lead > 0) munmap(base, lead);
  if (kHuge - lead > 0) munmap(base + lead + cap, kHuge - lead);
#ifdef MADV_HUGEPAGE
  madvise(base + lead, cap, MADV_HUGEPAGE);  // advice only: failure is harmless
#endif
  if (p_) munmap(p_, cap_);
  p_ = base + lead;
  cap_ = cap;
}

}  // namespace mvfit
