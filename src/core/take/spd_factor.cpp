#include "core/take/spd_factor.hpp"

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

}  // namespace mvfit::take
