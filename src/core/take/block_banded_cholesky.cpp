#include "core/take/block_banded_cholesky.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <new>
#include <string>

#include "core/common/error.hpp"
#include "core/take/blas.hpp"

namespace mvfit::take {

namespace {

using Mat = Eigen::MatrixXd;
using MapM = Eigen::Map<Mat>;
using MapV = Eigen::Map<Eigen::VectorXd>;

// In-place lower Cholesky of the lower triangle of the n x n a; false unless
// positive definite with a finite factor (NaN can pass a pivot test).
bool llt_lower(double* a, int n) {
  if (blas::potrf_lower(n, a, n) != 0) return false;
  for (int i = 0; i < n; ++i) {
    const double d = a[static_cast<size_t>(i) * n + i];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
  }
  return true;
}

}  // namespace

void BlockBandedCholesky::analyze(const SparsePattern& p) {
  check_pattern(p);
  factored_ = false;
  n_ = p.n;
  m_ = p.block_size > 0 && p.num_blocks > 0 ? p.block_size : 0;
  nb_ = m_ > 0 ? p.num_blocks : 0;
  const int nblk = m_ * nb_;
  t_ = n_ - nblk;
  band_ = 0;
  for (int j = 0; j < nblk; ++j) {  // rows are sorted: the last one before the tail's decides
    int k = p.colptr[static_cast<size_t>(j) + 1] - 1;
    while (p.rowind[static_cast<size_t>(k)] >= nblk) --k;  // the diagonal stops it
    band_ = std::max(band_, p.rowind[static_cast<size_t>(k)] / m_ - j / m_);
  }
  const size_t m = static_cast<size_t>(m_), t = static_cast<size_t>(t_);
  per_block_ = m * m * static_cast<size_t>(band_ + 1) + t * m;
  try {
    // Not zeroed here (factorize zeroes each block as it comes): a fresh
    // factor of 1 000 frames is 140 MB, and clearing it cost 12 % of a refine.
    l_.resize(per_block_ * static_cast<size_t>(nb_) + t * t);
    slot_.resize(static_cast<size_t>(p.nnz()));
    y_.resize(static_cast<size_t>(n_));
  } catch (const std::bad_alloc&) {
    fail(Errc::nomem, "block-banded Cholesky: no memory for the factor of " + std::to_string(n_) + " variables");
  }
  covered_.assign(static_cast<size_t>(nb_), 0);
  std::vector<size_t> in_diag(static_cast<size_t>(nb_), 0), in_rows(static_cast<size_t>(nb_), 0);
  // The take's smoothness terms couple a variable only to itself in the
  // neighbouring frames: then every band block is diagonal.
  diag_coupled_ = band_ == 2;
  for (int j = 0; j < n_; ++j) {
    const bool frame_col = j < nblk;
    const int bj = frame_col ? j / m_ : nb_, jl = frame_col ? j - bj * m_ : j - nblk;
    const double* base = frame_col ? diag(bj) : tail_block();
    int bi = bj;  // row i's block, followed along the sorted rows (no division per entry)
    for (int k = p.colptr[static_cast<size_t>(j)]; k < p.colptr[static_cast<size_t>(j) + 1]; ++k) {
      const int i = p.rowind[static_cast<size_t>(k)];
      const double* at;
      if (i < nblk) {  // a frame block: (i, j) of block (bi, bj), bi - bj <= band
        while (i >= (bi + 1) * m_) ++bi;
        const int il = i - bi * m_;
        at = (bi == bj ? diag(bi) : off(bi, bi - bj)) + static_cast<size_t>(jl) * m + static_cast<size_t>(il);
        if (bi == bj) ++in_diag[static_cast<size_t>(bj)];
        else if (il != jl) diag_coupled_ = false;
      } else if (frame_col) {  // a tail row of block column bj
        at = rows(bj) + static_cast<size_t>(jl) * t + static_cast<size_t>(i - nblk);
        ++in_rows[static_cast<size_t>(bj)];
      } else {
        at = tail_block() + static_cast<size_t>(jl) * t + static_cast<size_t>(i - nblk);
      }
      const size_t rel = static_cast<size_t>(at - base);
      if (rel > UINT32_MAX)
        fail(Errc::inval, "block-banded Cholesky: blocks of " + std::to_string(m_) + " variables are too large");
      slot_[static_cast<size_t>(k)] = static_cast<uint32_t>(rel);
    }
  }
  for (int k = 0; k < nb_; ++k)  // entries are distinct (sorted rows), so a full count is a full cover
    covered_[static_cast<size_t>(k)] = (in_diag[static_cast<size_t>(k)] == m * (m + 1) / 2 ? 1 : 0) |
                                       (in_rows[static_cast<size_t>(k)] == t * m ? 2 : 0);
  if (diag_coupled_) tmp_.resize(m * m);
  col_start_.resize(static_cast<size_t>(nb_) + 1);
  for (int k = 0; k <= nb_; ++k) col_start_[static_cast<size_t>(k)] = p.colptr[static_cast<size_t>(k) * m];
}

double BlockBandedCholesky::factor_nonzeros() const {
  const double m = m_, t = t_;
  return nb_ * (m * (m + 1) / 2 + band_ * m * m + t * m) + t * (t + 1) / 2;
}

void BlockBandedCholesky::gather(int k, const double* v, const DampedSystem* s) {
  double* base = k < nb_ ? diag(k) : tail_block();
  const int from = col_start_[static_cast<size_t>(k)];
  const int to = k < nb_ ? col_start_[static_cast<size_t>(k) + 1] : static_cast<int>(slot_.size());
  const uint32_t* slot = slot_.data();
  if (!s) {
    for (int e = from; e < to; ++e) base[slot[e]] = v[e];
    return;
  }
  // As SpdFactor::factorize_solve: the diagonal (each column's first entry)
  // damped, a held variable's other entries zero. Block column k's rows lie
  // in blocks k..k + band and the tail.
  const SparsePattern& p = *s->pattern;
  const int nblk = m_ * nb_;
  const int j0 = k < nb_ ? k * m_ : nblk, j1 = k < nb_ ? j0 + m_ : n_;
  bool any_held = false;
  if (s->held) {
    const int* hb = held_before_.data();
    any_held = hb[n_] - hb[nblk] > 0 || (k < nb_ && hb[std::min(nblk, j0 + m_ * (band_ + 1))] - hb[j0] > 0);
  }
  for (int j = j0; j < j1; ++j) {
    const int b = p.colptr[static_cast<size_t>(j)], e1 = p.colptr[static_cast<size_t>(j) + 1];
    const double d = v[b];
    base[slot[b]] = d + s->lambda * std::max(d, s->floor);
    if (!any_held) {
      for (int e = b + 1; e < e1; ++e) base[slot[e]] = v[e];
    } else if (s->held[j]) {
      for (int e = b + 1; e < e1; ++e) base[slot[e]] = 0.0;
    } else {
      for (int e = b + 1; e < e1; ++e) base[slot[e]] = s->held[p.rowind[static_cast<size_t>(e)]] ? 0.0 : v[e];
    }
  }
}

bool BlockBandedCholesky::factorize(const double* values) {
  if (n_ == 0) fail(Errc::inval, "block-banded Cholesky: factorize before analyze");
  return run(values, nullptr, nullptr);
}

bool BlockBandedCholesky::factorize_solve(const DampedSystem& s, const double* b, double* x) {
  if (n_ == 0) fail(Errc::inval, "block-banded Cholesky: factorize before analyze");
  if (!s.pattern || s.pattern->n != n_ || static_cast<size_t>(s.pattern->nnz()) != slot_.size() || !s.h)
    fail(Errc::inval, "block-banded Cholesky: the damped system's pattern is not the analysed one");
  if (s.held) {
    held_before_.resize(static_cast<size_t>(n_) + 1);
    held_before_[0] = 0;
    for (int i = 0; i < n_; ++i)
      held_before_[static_cast<size_t>(i) + 1] = held_before_[static_cast<size_t>(i)] + (s.held[i] != 0);
  }
  if (!run(s.h, &s, b)) return false;
  backward();
  std::copy(y_.begin(), y_.end(), x);
  return true;
}

// Left-looking by block columns: column k's diagonal block and the blocks
// below it (the next `band` blocks and the tail rows) take the updates of the
// columns before k that share their rows, then the solve with L_kk.
// Each block column is given its values just before it is factored, while it
// is in cache (zeroing the whole factor first streams it through memory once
// more: 15 % of the refinement at 1 000 frames); only the parts the pattern
// does not fill are zeroed. With b, block k of L y = b is solved as soon as
// L's block row k is final (its blocks are still in cache).
bool BlockBandedCholesky::run(const double* values, const DampedSystem* sys, const double* b) {
  factored_ = false;
  const int m = m_, t = t_;
  const size_t mm = static_cast<size_t>(m) * m;
  if (b) std::copy(b, b + n_, y_.begin());
  MapM s(tail_block(), t, t);
  s.setZero();
  gather(nb_, values, sys);
  // The products are BLAS-3 calls on m x m blocks (OpenBLAS: 1.8x Eigen's
  // kernels on the baseline x86-64 build, which cannot use AVX2/FMA).
  for (int k = 0; k < nb_; ++k) {
    const unsigned char cover = covered_[static_cast<size_t>(k)];
    if (!(cover & 1)) std::fill(diag(k), diag(k) + mm, 0.0);  // else: its upper part is never read
    // (On the diagonally coupled path, L(k + 1, k) past the first column is
    // assigned whole, its gathered diagonal kept: factor_band_diag_coupled.)
    const bool assigned = diag_coupled_ && k >= 1 && k + 1 < nb_;
    if (assigned)  // its diagonal only: the pattern may leave out some of it
      for (int i = 0; i < m; ++i) off(k + 1, 1)[static_cast<size_t>(i) * m + i] = 0.0;
    for (int q = assigned ? 2 : 1; q <= band_ && k + q < nb_; ++q)
      std::fill(off(k + q, q), off(k + q, q) + mm, 0.0);
    if (!(cover & 2)) std::fill(rows(k), rows(k) + static_cast<size_t>(t) * m, 0.0);
    gather(k, values, sys);
    if (!(diag_coupled_ ? factor_band_diag_coupled(k) : factor_band_generic(k))) return false;
    const double* d = diag(k);
    if (t > 0) {
      double* tk = rows(k);
      for (int l = std::max(0, k - band_); l < k; ++l) blas::gemm_nt_sub(t, m, m, rows(l), t, off(k, k - l), m, tk, t);
      blas::trsm_right_lt(t, m, d, m, tk, t);
      blas::syrk_sub(t, m, tk, t, s.data(), t);
    }
    if (b) forward_block(k);
  }
  if (t > 0 && !llt_lower(s.data(), t)) return false;
  if (b) forward_tail();
  factored_ = true;
  return true;
}

bool BlockBandedCholesky::factor_band_generic(int k) {
  const int m = m_;
  double* d = diag(k);
  for (int q = 1; q <= std::min(band_, k); ++q) blas::syrk_sub(m, m, off(k, q), m, d, m);
  if (!llt_lower(d, m)) return false;
  for (int q = 1; q <= band_ && k + q < nb_; ++q) {
    const int i = k + q;
    double* lik = off(i, q);
    for (int l = std::max(0, i - band_); l < k; ++l) blas::gemm_nt_sub(m, m, m, off(i, i - l), m, off(k, k - l), m, lik, m);
    blas::trsm_right_lt(m, m, d, m, lik, m);  // X L_kk^T = Y: X = Y L_kk^-T
  }
  return true;
}

// Band 2 with diagonal band blocks A(k + q, k). Then L(k + 2, k) =
// A(k + 2, k) L_kk^-T is upper triangular, so its two products are
// triangular ones: its update of the diagonal block two columns on is a LAUUM
// (m^3 / 3) instead of a SYRK (m^3), its update of L(k + 2, k + 1) a TRMM (m^3)
// instead of a GEMM (2 m^3): 5 m^3 per block column instead of 6.3 m^3.
// (An explicit L_kk^-1 would save the TRSM of L(k + 2, k) too, but LAPACK's
// triangular inverse is unblocked at this size: slower than what it saves.)
bool BlockBandedCholesky::factor_band_diag_coupled(int k) {
  const int m = m_;
  const size_t mm = static_cast<size_t>(m) * m;
  auto at = [m](int i, int j) { return static_cast<size_t>(j) * static_cast<size_t>(m) + static_cast<size_t>(i); };
  double* d = diag(k);
  double* tm = tmp_.data();
  if (k >= 1) blas::syrk_sub(m, m, off(k, 1), m, d, m);
  if (k >= 2) {  // lower(d) -= U U^T for the upper triangular U = L(k, k - 2)
    std::copy(off(k, 2), off(k, 2) + mm, tm);
    blas::lauum_upper(m, tm, m);
    for (int j = 0; j < m; ++j)
      for (int i = j; i < m; ++i) d[at(i, j)] -= tm[at(j, i)];
  }
  if (!llt_lower(d, m)) return false;
  if (k + 1 < nb_) {
    double* lik = off(k + 1, 1);
    if (k >= 1) {  // lik = A(k + 1, k) - U L(k, k - 1)^T for the upper triangular U = L(k + 1, k - 1)
      const double* lk = off(k, 1);
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) tm[at(i, j)] = lk[at(j, i)];
      blas::trmm_left_un(m, m, off(k + 1, 2), m, tm, m);
      // A(k + 1, k) is diagonal: only its diagonal was gathered (the rest of
      // lik is the last factorization's, not zeroed: run()).
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) lik[at(i, j)] = (i == j ? lik[at(i, j)] : 0.0) - tm[at(i, j)];
    }
    blas::trsm_right_lt(m, m, d, m, lik, m);
  }
  if (k + 2 < nb_) {  // L(k + 2, k) = A(k + 2, k) L_kk^-T; its lower part exactly 0
    double* lik = off(k + 2, 2);
    blas::trsm_right_lt(m, m, d, m, lik, m);
    for (int j = 0; j < m; ++j)
      for (int i = j + 1; i < m; ++i) lik[at(i, j)] = 0.0;
  }
  return true;
}

void BlockBandedCholesky::forward_block(int k) {
  const int m = m_, t = t_;
  auto seg = [&](int q) { return MapV(y_.data() + static_cast<size_t>(m) * q, m); };
  MapV yk = seg(k);
  for (int q = 1; q <= std::min(band_, k); ++q) yk.noalias() -= MapM(off(k, q), m, m) * seg(k - q);
  MapM(diag(k), m, m).triangularView<Eigen::Lower>().solveInPlace(yk);
  if (t > 0) MapV(y_.data() + static_cast<size_t>(m) * nb_, t).noalias() -= MapM(rows(k), t, m) * yk;
}

void BlockBandedCholesky::forward_tail() {
  const int t = t_;
  if (t == 0) return;
  MapV yt(y_.data() + static_cast<size_t>(m_) * nb_, t);
  MapM(tail_block(), t, t).triangularView<Eigen::Lower>().solveInPlace(yt);
}

void BlockBandedCholesky::backward() {
  const int m = m_, t = t_;
  auto seg = [&](int k) { return MapV(y_.data() + static_cast<size_t>(m) * k, m); };
  MapV yt(y_.data() + static_cast<size_t>(m) * nb_, t);
  if (t > 0) MapM(tail_block(), t, t).triangularView<Eigen::Lower>().transpose().solveInPlace(yt);
  for (int k = nb_ - 1; k >= 0; --k) {
    MapV yk = seg(k);
    if (t > 0) yk.noalias() -= MapM(rows(k), t, m).transpose() * yt;
    for (int q = 1; q <= band_ && k + q < nb_; ++q) yk.noalias() -= MapM(off(k + q, q), m, m).transpose() * seg(k + q);
    MapM(diag(k), m, m).triangularView<Eigen::Lower>().transpose().solveInPlace(yk);
  }
}

void BlockBandedCholesky::solve(const double* b, double* x) {
  if (!factored_) fail(Errc::inval, "block-banded Cholesky: solve without a factorization");
  std::copy(b, b + n_, y_.begin());
  for (int k = 0; k < nb_; ++k) forward_block(k);
  forward_tail();
  backward();
  std::copy(y_.begin(), y_.end(), x);
}

}  // namespace mvfit::take
