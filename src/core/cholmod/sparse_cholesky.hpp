// A sparse symmetric positive definite solver over SuiteSparse CHOLMOD, for
// comparison with the take refinement's own block-banded Cholesky in tests
// and benchmarks. It is not part of libmvfit: Debian's libcholmod carries
// GPL-2.0 modules (Supernodal, Modify, MatrixOps), and the library, Apache-2.0,
// must not need them (THIRD-PARTY.md). One object per thread; CHOLMOD's types
// stay out of this header.
#pragma once

#include <memory>

#include "core/take/spd_factor.hpp"

namespace mvfit::take {

class SparseCholesky : public SpdFactor {
 public:
  SparseCholesky();
  ~SparseCholesky() override;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  void analyze(const SparsePattern& pattern) override;
  bool factorize(const double* values) override;
  void solve(const double* b, double* x) override;
  int n() const override;
  bool factored() const override;
  double factor_nonzeros() const override;
  double flops() const;  // of the last factorization

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvfit::take
