// The take refinement's factorization interface: a sparse symmetric positive
// definite matrix whose pattern is analysed once, then refactored numerically
// for each new set of values - what a Levenberg-Marquardt loop over a fixed
// problem needs. Implementations: BlockBandedCholesky (the library's) and
// SparseCholesky over CHOLMOD (core/cholmod: tests and benchmarks only).
#pragma once

#include <memory>
#include <vector>

namespace mvfit::take {

// A lower-triangular compressed-column pattern (row indices sorted within each
// column, the diagonal present in every column).
struct SparsePattern {
  int n = 0;
  std::vector<int> colptr;  // n + 1
  std::vector<int> rowind;  // nnz, row >= column
  // Optional structure for BlockBandedCholesky: the first block_size x
  // num_blocks variables are num_blocks consecutive blocks (a take's frames),
  // the rest a dense tail. 0: none declared.
  int block_size = 0, num_blocks = 0;
  int nnz() const { return static_cast<int>(rowind.size()); }
};

// A factorization of a symmetric positive definite matrix with a fixed
// pattern: analysed once, refactored for each new set of values.
class SpdFactor {
 public:
  virtual ~SpdFactor() = default;
  // Analysis of the pattern (copied). Throws Errc::inval for a malformed
  // pattern, Errc::nomem / internal when the library fails.
  virtual void analyze(const SparsePattern& pattern) = 0;
  // Numeric factorization of the matrix with these values (pattern order).
  // Returns false if it is not positive definite (nothing usable to solve with).
  virtual bool factorize(const double* values) = 0;
  // Solves A x = b with the last successful factorization; b and x have n
  // entries and may alias.
  virtual void solve(const double* b, double* x) = 0;
  virtual int n() const = 0;
  virtual bool factored() const = 0;           // a factorization is there to solve with
  virtual double factor_nonzeros() const = 0;  // entries of L, for benchmarks
};

// Checks a pattern's columns (diagonal first, rows sorted and in range) and its
// declared blocks; throws Errc::inval naming what is wrong.
void check_pattern(const SparsePattern& p);

}  // namespace mvfit::take
