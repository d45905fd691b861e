#include "core/take/spd_factor.hpp"

#include <algorithm>
#include <string>

#include "core/common/error.hpp"

namespace mvfit::take {

void check_pattern(const SparsePattern& p) {
  if (p.n <= 0 || static_cast<int>(p.colptr.size()) != p.n + 1 || p.colptr[0] != 0 ||
      p.colptr[static_cast<size_t>(p.n)] != p.nnz())
    fail(Errc::inval, "sparse pattern: malformed column pointers");
  for (int j = 0; j < p.n; ++j) {
    const int b = p.colptr[static_cast<size_t>(j)], e = p.colptr[static_cast<size_t>(j) + 1];
    if (e <= b || p.rowind[static_cast<size_t>(b)] != j)
      fail(Errc::inval, "sparse pattern: column " + std::to_string(j) + " lacks its diagonal");
    for (int k = b + 1; k < e; ++k)
      if (p.rowind[static_cast<size_t>(k)] <= p.rowind[static_cast<size_t>(k) - 1] ||
          p.rowind[static_cast<size_t>(k)] >= p.n)
        fail(Errc::inval, "sparse pattern: rows of column " + std::to_string(j) + " not sorted or out of range");
  }
  if (p.block_size < 0 || p.num_blocks < 0 ||
      static_cast<long long>(p.block_size) * p.num_blocks > p.n)
    fail(Errc::inval, "sparse pattern: its blocks do not fit its " + std::to_string(p.n) + " variables");
}

bool SpdFactor::factorize_solve(const DampedSystem& s, const double* b, double* x) {
  const SparsePattern& p = *s.pattern;
  if (p.n != n()) fail(Errc::inval, "damped system: its pattern is not the analysed one");
  damped_.resize(static_cast<size_t>(p.nnz()));
  for (int j = 0; j < p.n; ++j) {
    const bool hj = s.held && s.held[j];
    for (int k = p.colptr[static_cast<size_t>(j)]; k < p.colptr[static_cast<size_t>(j) + 1]; ++k) {
      const int i = p.rowind[static_cast<size_t>(k)];
      const double v = s.h[k];
      damped_[static_cast<size_t>(k)] =
          i == j ? v + s.lambda * std::max(v, s.floor) : (hj || (s.held && s.held[i])) ? 0.0 : v;
    }
  }
  if (!factorize(damped_.data())) return false;
  solve(b, x);
  return true;
}

}  // namespace mvfit::take
