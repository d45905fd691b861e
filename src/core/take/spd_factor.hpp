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

// A Levenberg-Marquardt system over a pattern: the matrix H (values in
// pattern order) with lambda * max(H_ii, floor) added to each diagonal entry,
// and each held variable's row and column zeroed but for its (damped)
// diagonal, so that variable decouples (take_solver.cpp).
struct DampedSystem {
  const SparsePattern* pattern = nullptr;  // the analysed one
  const double* h = nullptr;
  double lambda = 0.0, floor = 0.0;
  const char* held = nullptr;  // n flags (nonzero: held), or null for none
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
  // Factors the damped system s and solves it for b into x (n entries each;
  // they may alias); false, with nothing to solve with, if it is not positive
  // definite. This default forms the values in a buffer of its own, then
  // factorize() and solve(); BlockBandedCholesky damps while it gathers each
  // block's values and substitutes forwards as each block is factored (one
  // pass less over the factor and none over a copy of the values).
  virtual bool factorize_solve(const DampedSystem& s, const double* b, double* x);
  virtual int n() const = 0;
  virtual bool factored() const = 0;           // a factorization is there to solve with
  virtual double factor_nonzeros() const = 0;  // entries of L, for benchmarks

 private:
  std::vector<double> damped_;  // factorize_solve's values (the default's)
};

// Checks a pattern's columns (diagonal first, rows sorted and in range) and its
// declared blocks; throws Errc::inval naming what is wrong.
void check_pattern(const SparsePattern& p);

}  // namespace mvfit::take
