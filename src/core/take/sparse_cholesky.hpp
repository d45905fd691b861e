// A sparse symmetric positive definite solver over SuiteSparse CHOLMOD: the
// pattern is analysed (fill-reducing ordering, symbolic factorization) once,
// then refactored numerically for each new set of values with the same
// pattern - what a Levenberg-Marquardt loop over a fixed problem needs.
// One object per thread; CHOLMOD's types stay out of this header.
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
  int nnz() const { return static_cast<int>(rowind.size()); }
};

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Symbolic analysis of the pattern (copied). Throws Errc::inval for a
  // malformed pattern, Errc::nomem / internal when CHOLMOD fails.
  void analyze(const SparsePattern& pattern);
  // Numeric factorization of the matrix with these values (pattern order).
  // Returns false if it is not positive definite (nothing usable to solve with).
  bool factorize(const double* values);
  // Solves A x = b with the last successful factorization; b and x have n
  // entries and may alias.
  void solve(const double* b, double* x);

  int n() const;
  double factor_nonzeros() const;  // entries of L, for benchmarks
  double flops() const;            // of the last factorization

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvfit::take
