// A Cholesky factorization for the take's normal equations: num_blocks blocks
// of block_size variables in order (the frames), each coupled only to the next
// `band` blocks (the smoothness terms), then a dense tail of any size (the
// shared shape and whatever else every frame sees) coupled to every block. L
// has the same structure - banded blocks, dense tail rows, a dense tail block -
// and is computed with BLAS-3 calls on dense blocks, block column by block column; a
// general sparse factorization (CHOLMOD's simplicial one, without a tuned BLAS)
// spends most of its time on the same fill entry by entry.
#pragma once

#include <vector>

#include "core/common/big_array.hpp"

#include "core/take/spd_factor.hpp"

namespace mvfit::take {

class BlockBandedCholesky : public SpdFactor {
 public:
  // The pattern's block_size and num_blocks give the blocks (0 blocks: one
  // dense matrix); the band is the widest block distance the pattern has.
  // Throws Errc::inval for a malformed pattern or blocks outside it.
  void analyze(const SparsePattern& pattern) override;
  bool factorize(const double* values) override;
  void solve(const double* b, double* x) override;
  int n() const override { return n_; }
  bool factored() const override { return factored_; }
  double factor_nonzeros() const override;

  int band() const { return band_; }
  int tail() const { return t_; }
  // True when every block below the diagonal couples each variable only to
  // the same variable of the other block (a diagonal block: the take's
  // smoothness terms) and the band is 2: factorize then takes the cheaper
  // path of factor_band_diag_coupled (same result to rounding).
  bool diagonal_coupling() const { return diag_coupled_; }

 private:
  int n_ = 0, m_ = 0, nb_ = 0, band_ = 0, t_ = 0;
  bool factored_ = false, diag_coupled_ = false;
  std::vector<double> tmp_;  // m x m scratch of the diagonally coupled path
  // The factor, column-major blocks in one buffer: per block k its diagonal
  // block (m x m, lower triangle), its band blocks (k, k - d) for d = 1..band
  // (m x m each) and its tail rows (t x m); then the t x t tail block.
  BigArray<double> l_;
  size_t per_block_ = 0;
  BigArray<size_t> slot_;  // per pattern entry: its place in l_
  std::vector<int> col_start_;  // nb + 1: block column k's entries, then the tail's, in pattern order
  std::vector<double> y_;     // solve scratch

  // Block column k's diagonal block and band blocks; false if not positive definite.
  bool factor_band_generic(int k);
  bool factor_band_diag_coupled(int k);

  double* diag(int k) { return l_.data() + per_block_ * static_cast<size_t>(k); }
  double* off(int k, int d) { return diag(k) + static_cast<size_t>(m_) * m_ * static_cast<size_t>(d); }
  double* rows(int k) { return off(k, band_ + 1); }
  double* tail_block() { return diag(nb_); }
};

}  // namespace mvfit::take
