#include "core/fit/dense_solver.hpp"

#include <atomic>
#include <cmath>
#include <cstddef>
#include <mutex>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <HSLLoader.h>

// LAPACK (Bunch-Kaufman), with gfortran's hidden length of the CHARACTER argument.
extern "C" {
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info, std::size_t uplo_len);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace mvfit::fit {
namespace {

// Layout of the caller's arrays after a factorization:
//   IW[0] = mode (1: Cholesky L in A, 2: Bunch-Kaufman L and D in A), IW[1] = n,
//   IW[2 .. 2+n) = LAPACK's pivots (mode 2);  A[0 .. n*n) = the factor, column-major.
constexpr int kHeader = 2;
constexpr int kCholesky = 1, kBunchKaufman = 2;

std::atomic<long> g_factorizations{0};

struct Scratch {
  std::vector<double> values;  // the triplet values (A is overwritten by the factor)
  std::vector<double> work;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// The lower triangle of the matrix (1-based triplets, either triangle, duplicates
// summed, out-of-range entries ignored as MA27 does) into f; the rest is zero.
void assemble_lower(Eigen::Map<Eigen::MatrixXd>& f, int nz, const int* irn, const int* icn,
                    const std::vector<double>& values) {
  const int dim = static_cast<int>(f.rows());
  f.setZero();
  for (int k = 0; k < nz; ++k) {
    int i = irn[k] - 1, j = icn[k] - 1;
    if (i < 0 || i >= dim || j < 0 || j >= dim) continue;
    if (i < j) std::swap(i, j);
    f(i, j) += values[static_cast<std::size_t>(k)];
  }
}

void clear_info(int* info) {
  for (int i = 0; i < 20; ++i) info[i] = 0;
}

// Eigenvalue signs of D from a Bunch-Kaufman factorization (lower storage):
// returns the number of negative eigenvalues and counts (near-)zero ones.
int bk_inertia(const double* f, int n, const int* ipiv, double tiny, int& zeros) {
  int neg = 0;
  zeros = 0;
  for (int k = 0; k < n; ++k) {
    const double d = f[static_cast<std::size_t>(k) * n + k];
    if (ipiv[k] > 0 || k + 1 == n) {
      if (std::abs(d) <= tiny) ++zeros;
      else if (d < 0.0) ++neg;
      continue;
    }
    // 2 x 2 block at (k, k+1).
    const double e = f[static_cast<std::size_t>(k) * n + k + 1];
    const double d2 = f[static_cast<std::size_t>(k + 1) * n + k + 1];
    const double det = d * d2 - e * e, tr = d + d2;
    if (std::abs(det) <= tiny * (std::abs(d) + std::abs(d2) + std::abs(e))) {
      ++zeros;
      if (tr < 0.0) ++neg;
    } else if (det < 0.0) {
      ++neg;
    } else if (tr < 0.0) {
      neg += 2;
    }
    ++k;
  }
  return neg;
}

}  // namespace

extern "C" {

void dense_ma27id(int* icntl, double* cntl) {
  for (int i = 0; i < 30; ++i) icntl[i] = 0;
  for (int i = 0; i < 5; ++i) cntl[i] = 0.0;
}

void dense_ma27ad(int* n, int* nz, const int* irn, const int* icn, int*, int*, int* ikeep, int*,
                  int* nsteps, int* iflag, int*, double*, int* info, double* ops) {
  clear_info(info);
  const int dim = *n;
  if (dim < 1 || *nz < 0) {
    info[0] = *iflag = -1;  // MA27: N or NZ out of range
    return;
  }
  int out_of_range = 0;
  for (int k = 0; k < *nz; ++k)
    if (irn[k] < 1 || irn[k] > dim || icn[k] < 1 || icn[k] > dim) ++out_of_range;
  for (int i = 0; i < 3 * dim; ++i) ikeep[i] = 0;
  *nsteps = 1;
  *ops = static_cast<double>(dim) * dim * dim / 3.0;
  info[0] = *iflag = out_of_range ? 1 : 0;  // MA27: 1 = entries ignored (warning)
  info[1] = out_of_range;
  info[4] = dim * dim;       // NRLNEC: reals for the factor
  info[5] = kHeader + dim;   // NIRNEC: header and pivots
}

void dense_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw,
                  int* liw, int*, int*, int* maxfrt, int*, int*, double*, int* info) {
  clear_info(info);
  const int dim = *n;
  const std::size_t nn = static_cast<std::size_t>(dim) * dim;
  if (dim < 1 || *nz < 0) {
    info[0] = -1;
    return;
  }
  if (*liw < kHeader + dim) {
    info[0] = -3;
    info[1] = kHeader + dim;
    return;
  }
  if (static_cast<std::size_t>(*la) < nn) {
    info[0] = -4;
    info[1] = static_cast<int>(nn);
    return;
  }
  g_factorizations.fetch_add(1, std::memory_order_relaxed);
  Scratch& s = scratch();
  s.values.assign(a, a + *nz);
  for (double v : s.values)
    if (!std::isfinite(v)) {
      info[0] = -1;  // not MA27's, but a clear "cannot factorize" for Ipopt
      return;
    }
  // Assemble straight into A (the factor's place); both factorizations read
  // only the lower triangle.
  Eigen::Map<Eigen::MatrixXd> f(a, dim, dim);
  assemble_lower(f, *nz, irn, icn, s.values);
  *maxfrt = dim;
  // Cholesky first. For n of a few dozen Eigen's unblocked kernel is about
  // twice as fast as its blocked one (the blocks are too small to pay back
  // their packing): 16 vs 29 us at n = 85.
  if (Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(f) < 0) {
    iw[0] = kCholesky;
    iw[1] = dim;
    info[14] = 0;
    return;
  }
  // Not positive definite (rare: Ipopt then regularizes): the Cholesky
  // overwrote A, so assemble again for Bunch-Kaufman's inertia (and solve).
  assemble_lower(f, *nz, irn, icn, s.values);
  const double scale = f.triangularView<Eigen::Lower>().toDenseMatrix().cwiseAbs().maxCoeff();
  int lwork = 64 * dim, lapack_info = 0;
  s.work.resize(static_cast<std::size_t>(lwork));
  dsytrf_("L", &dim, a, &dim, iw + kHeader, s.work.data(), &lwork, &lapack_info, 1);
  if (lapack_info < 0) {
    info[0] = -1;
    return;
  }
  iw[0] = kBunchKaufman;
  iw[1] = dim;
  int zeros = 0;
  const double tiny = dim * 1e-15 * std::max(scale, 1e-300);
  info[14] = bk_inertia(a, dim, iw + kHeader, tiny, zeros);
  if (zeros > 0 || lapack_info > 0) {
    info[0] = 3;  // MA27: rank deficient
    info[1] = dim - std::max(zeros, 1);
  }
}

void dense_ma27cd(int* n, double* a, int*, int* iw, int*, double*, int*, double* rhs, int*, int*,
                  int*, double*) {
  const int dim = *n;
  Eigen::Map<Eigen::VectorXd> x(rhs, dim);
  if (iw[0] == kCholesky && iw[1] == dim) {
    Eigen::Map<const Eigen::MatrixXd> l(a, dim, dim);
    l.triangularView<Eigen::Lower>().solveInPlace(x);
    l.transpose().triangularView<Eigen::Upper>().solveInPlace(x);
  } else if (iw[0] == kBunchKaufman && iw[1] == dim) {
    const int one = 1;
    int lapack_info = 0;
    dsytrs_("L", &dim, &one, a, &dim, iw + kHeader, rhs, &dim, &lapack_info, 1);
  }
}

}  // extern "C"

long dense_solver_factorizations() { return g_factorizations.load(std::memory_order_relaxed); }

bool install_dense_solver() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    if (!LSL_isMA27available())
      LSL_setMA27(dense_ma27ad, dense_ma27bd, dense_ma27cd, dense_ma27id);
    ok = LSL_isMA27available() != 0;
  });
  return ok;
}

}  // namespace mvfit::fit
