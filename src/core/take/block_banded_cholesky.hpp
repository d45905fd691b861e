// A Cholesky factorization for the take's normal equations: num_blocks blocks
// of block_size variables in order (the frames), each coupled only to the next
// `band` blocks (the smoothness terms), then a dense tail of any size (the
// shared shape and whatever else every frame sees) coupled to every block. L
// has the same structure - banded blocks, dense tail rows, a dense tail block -
// and is computed with BLAS-3 calls on dense blocks, block column by block column; a
// general sparse factorization (CHOLMOD's simplicial one, without a tuned BLAS)
// spends most of its time on the same fill entry by entry.
#pragma once

#include <cstdint>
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
  // Damps each block column's values as it gathers them and substitutes
  // forwards as each block is factored, while its blocks are in cache; only
  // the backward substitution is a pass of its own.
  bool factorize_solve(const DampedSystem& s, const double* b, double* x) override;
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
  // Per pattern entry: its place in l_ from its block column's diag(k) (the
  // tail's: from tail_block()); 32 bits, as a block column spans < 4 G values.
  BigArray<uint32_t> slot_;
  std::vector<int> col_start_;  // nb + 1: block column k's entries, then the tail's, in pattern order
  // Per block column: bit 0, the pattern fills its diagonal block's lower
  // triangle; bit 1, its tail rows (then they need no zeroing first).
  std::vector<unsigned char> covered_;
  std::vector<int> held_before_;  // factorize_solve: held variables before each index
  std::vector<double> y_;     // solve scratch

  bool run(const double* values, const DampedSystem* s, const double* b);
  // Block column k's values (k == nb_: the tail's) into the factor, damped by s if given.
  void gather(int k, const double* values, const DampedSystem* s);
  // Block column k's diagonal block and band blocks; false if not positive definite.
  bool factor_band_generic(int k);
  bool factor_band_diag_coupled(int k);
  void forward_block(int k);  // y_: block k of L y = b, once L's block row k is final
  void forward_tail();
  void backward();  // y_: L^T x = y

  double* diag(int k) { return l_.data() + per_block_ * static_cast<size_t>(k); }
  double* off(int k, int d) { return diag(k) + static_cast<size_t>(m_) * m_ * static_cast<size_t>(d); }
  double* rows(int k) { return off(k, band_ + 1); }
  double* tail_block() { return diag(nb_); }
};

}  // namespace mvfit::take
