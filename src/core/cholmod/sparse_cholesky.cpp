#include "core/cholmod/sparse_cholesky.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "core/common/error.hpp"

namespace mvfit::take {

struct SparseCholesky::Impl {
  cholmod_common c;
  cholmod_sparse* a = nullptr;
  cholmod_factor* l = nullptr;
  cholmod_dense* b = nullptr;
  bool factored = false;
  Impl() {
    cholmod_start(&c);
    c.print = 0;
    c.error_handler = nullptr;  // errors come back as status codes
    // The problems here are banded along time (frames in order, the shape
    // last): that order is already a good elimination order (AMD and METIS
    // found no less fill and cost more to analyse: bench_take). CHOLMOD's
    // supernodal mode pays off only with a tuned BLAS, which Debian does not
    // install by default, so it is left to CHOLMOD's choice.
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.postorder = 0;
    c.supernodal = CHOLMOD_AUTO;
    c.final_ll = 1;
  }
  ~Impl() {
    cholmod_free_dense(&b, &c);
    cholmod_free_factor(&l, &c);
    cholmod_free_sparse(&a, &c);
    cholmod_finish(&c);
  }
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;

int SparseCholesky::n() const { return impl_->a ? static_cast<int>(impl_->a->nrow) : 0; }
bool SparseCholesky::factored() const { return impl_->factored; }
double SparseCholesky::factor_nonzeros() const { return impl_->c.lnz; }
double SparseCholesky::flops() const { return impl_->c.fl; }

void SparseCholesky::analyze(const SparsePattern& p) {
  Impl& m = *impl_;
  check_pattern(p);
  cholmod_free_factor(&m.l, &m.c);
  cholmod_free_sparse(&m.a, &m.c);
  cholmod_free_dense(&m.b, &m.c);
  m.factored = false;
  m.a = cholmod_allocate_sparse(static_cast<size_t>(p.n), static_cast<size_t>(p.n), static_cast<size_t>(p.nnz()),
                                1, 1, -1, CHOLMOD_REAL, &m.c);
  if (!m.a) fail(Errc::nomem, "CHOLMOD could not allocate the matrix");
  std::memcpy(m.a->p, p.colptr.data(), p.colptr.size() * sizeof(int));
  std::memcpy(m.a->i, p.rowind.data(), p.rowind.size() * sizeof(int));
  std::fill(static_cast<double*>(m.a->x), static_cast<double*>(m.a->x) + p.nnz(), 0.0);
  for (int j = 0; j < p.n; ++j) static_cast<double*>(m.a->x)[p.colptr[static_cast<size_t>(j)]] = 1.0;
  m.l = cholmod_analyze(m.a, &m.c);
  if (!m.l || m.c.status < CHOLMOD_OK) fail(Errc::nomem, "CHOLMOD could not analyse the pattern");
  m.b = cholmod_allocate_dense(static_cast<size_t>(p.n), 1, static_cast<size_t>(p.n), CHOLMOD_REAL, &m.c);
  if (!m.b) fail(Errc::nomem, "CHOLMOD could not allocate a vector");
}

bool SparseCholesky::factorize(const double* values) {
  Impl& m = *impl_;
  if (!m.a) fail(Errc::inval, "SparseCholesky: factorize before analyze");
  std::memcpy(m.a->x, values, m.a->nzmax * sizeof(double));
  m.factored = false;
  const int ok = cholmod_factorize(m.a, m.l, &m.c);
  if (!ok || m.c.status == CHOLMOD_OUT_OF_MEMORY) fail(Errc::nomem, "CHOLMOD ran out of memory factorizing");
  if (m.c.status == CHOLMOD_NOT_POSDEF || m.l->minor < m.l->n) return false;
  m.factored = true;
  return true;
}

void SparseCholesky::solve(const double* b, double* x) {
  Impl& m = *impl_;
  if (!m.factored) fail(Errc::inval, "SparseCholesky: solve without a factorization");
  std::memcpy(m.b->x, b, m.b->nrow * sizeof(double));
  cholmod_dense* r = cholmod_solve(CHOLMOD_A, m.l, m.b, &m.c);
  if (!r) fail(Errc::nomem, "CHOLMOD could not solve");
  std::memcpy(x, r->x, m.b->nrow * sizeof(double));
  cholmod_free_dense(&r, &m.c);
}

}  // namespace mvfit::take
